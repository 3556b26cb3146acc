// lbm/io: implementation of the HDF5 wrapper and the XDMF sidecar (see hdf5_file.hpp).
#include "lbm/io/hdf5_file.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace lbstall::io {

// The header stores the file id as std::int64_t so that it need not include hdf5.h.
static_assert(std::is_same_v<hid_t, std::int64_t>, "hid_t is expected to be int64_t (HDF5 >= 1.10)");

namespace {

// Owns one HDF5 identifier and releases it with the matching H5?close function, so that
// every early throw below leaves no dangling handle (which would keep the file open).
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership / takes ownership of another id (closing the one held).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }
  void reset(hid_t id) {
    if (id_ >= 0) close_(id_);
    id_ = id;
  }

 private:
  hid_t id_;
  Closer close_;
};

// The library prints its whole error stack to stderr by default; we report failures as
// one-line exceptions instead. Debian's HDF5 is built thread-safe, which makes this
// setting per thread, so it is re-applied at every entry point rather than once.
void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void fail(const std::string& what, const std::string& path, const std::string& file) {
  throw std::runtime_error("cannot " + what + " '" + path + "' in HDF5 file '" + file + "'");
}

// Link-creation property list that makes H5Gcreate/H5Dcreate build missing parent groups.
hid_t intermediate_groups_lcpl() {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  if (lcpl >= 0 && H5Pset_create_intermediate_group(lcpl, 1) < 0) {
    H5Pclose(lcpl);
    return -1;
  }
  return lcpl;
}

// H5Lexists only checks the last path component and fails if a parent is missing, so
// walk the path one component at a time.
bool path_exists(hid_t file, const std::string& path) {
  std::string prefix;
  std::size_t pos = 0;
  while (pos < path.size()) {
    std::size_t next = path.find('/', pos);
    if (next == std::string::npos) next = path.size();
    if (next > pos) {
      prefix.push_back('/');
      prefix.append(path, pos, next - pos);
      if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      // A link may exist but dangle, or point through a dataset; require a real object.
      if (H5Oexists_by_name(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    pos = next + 1;
  }
  return true;  // "" and "/" name the root group
}

// Replaces any existing attribute `name` on `object` with one of the given type and
// dataspace holding `data` (in memory type `mem_type`).
void write_attribute(hid_t file, const std::string& filename, const std::string& object,
                     const std::string& name, hid_t file_type, hid_t mem_type, hid_t space,
                     const void* data) {
  silence_hdf5_errors();
  const std::string where = object + "@" + name;
  // Attributes may be put on groups that hold nothing else (e.g. /events), so a missing
  // object is created as a group rather than treated as an error.
  if (!path_exists(file, object)) {
    Handle lcpl(intermediate_groups_lcpl(), H5Pclose);
    Handle group(H5Gcreate2(file, object.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group.valid()) fail("create group for attribute", where, filename);
  }
  Handle obj(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) fail("open object for attribute", where, filename);

  // HDF5 has no "replace" for attributes, and the old one may differ in type or shape.
  const htri_t present = H5Aexists(obj.get(), name.c_str());
  if (present < 0) fail("query attribute", where, filename);
  if (present > 0 && H5Adelete(obj.get(), name.c_str()) < 0) fail("replace attribute", where, filename);

  Handle attr(H5Acreate2(obj.get(), name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail("create attribute", where, filename);
  if (H5Awrite(attr.get(), mem_type, data) < 0) fail("write attribute", where, filename);
}

// Creates a contiguous float64 dataset of the given shape and writes `values` into it.
void write_dataset(hid_t file, const std::string& filename, const std::string& path, const double* values,
                   const hsize_t* dims, int rank) {
  silence_hdf5_errors();
  // Silently replacing a dataset would hide a caller writing the same snapshot twice and
  // would leak its file space, so an existing path is an error.
  if (path_exists(file, path)) fail("write dataset (it already exists)", path, filename);

  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Handle lcpl(intermediate_groups_lcpl(), H5Pclose);
  if (!space.valid() || !lcpl.valid()) fail("prepare dataset", path, filename);
  Handle dset(H5Dcreate2(file, path.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose);
  if (!dset.valid()) fail("create dataset", path, filename);

  hsize_t count = 1;
  for (int d = 0; d < rank; ++d) count *= dims[d];
  // An empty vector may have a null data pointer, which H5Dwrite rejects.
  if (count > 0 && H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail("write dataset", path, filename);
}

}  // namespace

H5File::H5File(const std::string& filename, Mode mode) : filename_(filename) {
  silence_hdf5_errors();
  if (mode == Mode::read) {
    id_ = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id_ < 0) throw std::runtime_error("cannot open '" + filename + "' as an HDF5 file");
    return;
  }
  // Evictions off: see the class comment (crash safety). The cache then holds all dirty
  // metadata until the next flush, a few MB for a run file.
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5AC_cache_config_t mdc;
  mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (!fapl.valid() || H5Pget_mdc_config(fapl.get(), &mdc) < 0)
    throw std::runtime_error("cannot configure HDF5 for '" + filename + "'");
  mdc.evictions_enabled = 0;
  mdc.incr_mode = H5C_incr__off;
  mdc.flash_incr_mode = H5C_flash_incr__off;
  mdc.decr_mode = H5C_decr__off;
  if (H5Pset_mdc_config(fapl.get(), &mdc) < 0) throw std::runtime_error("cannot configure HDF5 for '" + filename + "'");
  if (mode == Mode::append) {
    id_ = H5Fopen(filename.c_str(), H5F_ACC_RDWR, fapl.get());
    if (id_ < 0) throw std::runtime_error("cannot reopen '" + filename + "' to continue writing it");
    return;
  }
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!fcpl.valid() || H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, 0, 1) < 0)
    throw std::runtime_error("cannot configure HDF5 for '" + filename + "'");
  id_ = H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id_ < 0) throw std::runtime_error("cannot create output file '" + filename + "'");
}

H5File::~H5File() {
  // All other handles are scoped to single calls, so this really releases the file.
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::create_group(const std::string& path) {
  silence_hdf5_errors();
  if (path_exists(id_, path)) return;
  Handle lcpl(intermediate_groups_lcpl(), H5Pclose);
  Handle group(H5Gcreate2(id_, path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.valid()) fail("create group", path, filename_);
}

bool H5File::exists(const std::string& path) const {
  silence_hdf5_errors();
  return path_exists(id_, path);
}

void H5File::set_attribute(const std::string& object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(id_, filename_, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void H5File::set_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  write_attribute(id_, filename_, object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &value);
}

void H5File::set_attribute(const std::string& object, const std::string& name, const std::string& value) {
  silence_hdf5_errors();
  // Variable-length UTF-8: h5py returns these as str (fixed-length ones come back as bytes).
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    fail("prepare string attribute", object + "@" + name, filename_);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const char* text = value.c_str();  // a vlen string is written as a pointer to its chars
  write_attribute(id_, filename_, object, name, type.get(), type.get(), space.get(), &text);
}

void H5File::set_attribute(const std::string& object, const std::string& name, const std::vector<double>& value) {
  const hsize_t dims[1] = {value.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  // A zero-length attribute needs some non-null buffer pointer; nothing is read from it.
  const double dummy = 0;
  write_attribute(id_, filename_, object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(),
                  value.empty() ? &dummy : value.data());
}

void H5File::write(const std::string& path, const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  write_dataset(id_, filename_, path, values.data(), dims, 1);
}

void H5File::write_2d(const std::string& path, const double* values, std::size_t ny, std::size_t nx) {
  // HDF5 (like C and numpy) is row-major: (ny, nx) with x fastest matches our memory order.
  const hsize_t dims[2] = {ny, nx};
  write_dataset(id_, filename_, path, values, dims, 2);
}

void H5File::append(const std::string& path, double value) {
  silence_hdf5_errors();
  if (!path_exists(id_, path)) {
    // Unlimited 1-D dataset; chunks of 1024 values (8 KiB) keep per-step appends cheap
    // without bloating short series.
    const hsize_t zero[1] = {0};
    const hsize_t unlimited[1] = {H5S_UNLIMITED};
    const hsize_t chunk[1] = {1024};
    Handle space(H5Screate_simple(1, zero, unlimited), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    Handle lcpl(intermediate_groups_lcpl(), H5Pclose);
    if (!space.valid() || !dcpl.valid() || !lcpl.valid() || H5Pset_chunk(dcpl.get(), 1, chunk) < 0)
      fail("prepare time series", path, filename_);
    Handle created(H5Dcreate2(id_, path.c_str(), H5T_IEEE_F64LE, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                   H5Dclose);
    if (!created.valid()) fail("create time series", path, filename_);
  }

  Handle dset(H5Dopen2(id_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) fail("open time series", path, filename_);
  hsize_t size[1] = {0};
  {
    Handle old_space(H5Dget_space(dset.get()), H5Sclose);
    if (!old_space.valid() || H5Sget_simple_extent_ndims(old_space.get()) != 1)
      fail("append to (not a 1-D dataset)", path, filename_);
    H5Sget_simple_extent_dims(old_space.get(), size, nullptr);
  }

  const hsize_t new_size[1] = {size[0] + 1};
  if (H5Dset_extent(dset.get(), new_size) < 0) fail("extend time series", path, filename_);
  // The file dataspace must be fetched again after the extent changed.
  Handle file_space(H5Dget_space(dset.get()), H5Sclose);
  const hsize_t one[1] = {1};
  Handle mem_space(H5Screate_simple(1, one, nullptr), H5Sclose);
  if (!file_space.valid() || !mem_space.valid() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, size, nullptr, one, nullptr) < 0 ||
      H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, &value) < 0)
    fail("append to time series", path, filename_);
}

void H5File::write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  silence_hdf5_errors();
  if (path_exists(id_, path)) fail("write dataset (it already exists)", path, filename_);
  const hsize_t dims[1] = {bytes.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle lcpl(intermediate_groups_lcpl(), H5Pclose);
  if (!space.valid() || !lcpl.valid()) fail("prepare dataset", path, filename_);
  Handle dset(H5Dcreate2(id_, path.c_str(), H5T_STD_U8LE, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose);
  if (!dset.valid()) fail("create dataset", path, filename_);
  if (!bytes.empty() && H5Dwrite(dset.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
    fail("write dataset", path, filename_);
}

namespace {

// Opens dataset `path` and returns its element count, checking its class.
hsize_t open_dataset(hid_t file, const std::string& filename, const std::string& path, H5T_class_t cls,
                     std::size_t size, Handle& out) {
  silence_hdf5_errors();
  if (!path_exists(file, path)) fail("find dataset", path, filename);
  Handle dset(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dset.valid()) fail("open dataset", path, filename);
  Handle type(H5Dget_type(dset.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != cls || H5Tget_size(type.get()) != size)
    fail("read dataset (unexpected type)", path, filename);
  Handle space(H5Dget_space(dset.get()), H5Sclose);
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (n < 0) fail("read dataset shape", path, filename);
  out.reset(dset.release());
  return static_cast<hsize_t>(n);
}

}  // namespace

std::vector<unsigned char> H5File::read_bytes(const std::string& path) const {
  Handle dset(-1, H5Dclose);
  const hsize_t n = open_dataset(id_, filename_, path, H5T_INTEGER, 1, dset);
  std::vector<unsigned char> v(n);
  if (n > 0 && H5Dread(dset.get(), H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("read dataset", path, filename_);
  return v;
}

std::vector<double> H5File::read(const std::string& path) const {
  Handle dset(-1, H5Dclose);
  const hsize_t n = open_dataset(id_, filename_, path, H5T_FLOAT, 8, dset);
  std::vector<double> v(n);
  if (n > 0 && H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail("read dataset", path, filename_);
  return v;
}

namespace {

// Opens attribute object@name; false if it is missing. Checks the type class.
bool open_attribute(hid_t file, const std::string& filename, const std::string& object, const std::string& name,
                    H5T_class_t cls, Handle& attr) {
  silence_hdf5_errors();
  const std::string where = object + "@" + name;
  if (!path_exists(file, object)) return false;
  const htri_t present = H5Aexists_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT);
  if (present < 0) fail("query attribute", where, filename);
  if (present == 0) return false;
  Handle a(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  Handle type(a.valid() ? H5Aget_type(a.get()) : -1, H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != cls) fail("read attribute (unexpected type)", where, filename);
  attr.reset(a.release());
  return true;
}

}  // namespace

bool H5File::get_attribute(const std::string& object, const std::string& name, std::string& value) const {
  Handle attr(-1, H5Aclose);
  if (!open_attribute(id_, filename_, object, name, H5T_STRING, attr)) return false;
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    fail("prepare string attribute", object + "@" + name, filename_);
  char* text = nullptr;
  if (H5Aread(attr.get(), type.get(), &text) < 0 || !text) fail("read attribute", object + "@" + name, filename_);
  value = text;
  H5free_memory(text);
  return true;
}

bool H5File::get_attribute(const std::string& object, const std::string& name, double& value) const {
  Handle attr(-1, H5Aclose);
  if (!open_attribute(id_, filename_, object, name, H5T_FLOAT, attr)) return false;
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) fail("read attribute", object + "@" + name, filename_);
  return true;
}

bool H5File::get_attribute(const std::string& object, const std::string& name, std::int64_t& value) const {
  Handle attr(-1, H5Aclose);
  if (!open_attribute(id_, filename_, object, name, H5T_INTEGER, attr)) return false;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0) fail("read attribute", object + "@" + name, filename_);
  return true;
}

std::vector<std::string> H5File::children(const std::string& group) const {
  silence_hdf5_errors();
  std::vector<std::string> names;
  if (!path_exists(id_, group)) return names;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT), H5Gclose);
  H5G_info_t info;
  if (!g.valid() || H5Gget_info(g.get(), &info) < 0) fail("list group", group, filename_);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail("list group", group, filename_);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

void H5File::truncate(const std::string& path, std::size_t n) {
  Handle dset(-1, H5Dclose);
  const hsize_t size = open_dataset(id_, filename_, path, H5T_FLOAT, 8, dset);
  if (n > size) fail("truncate (it is shorter)", path, filename_);
  const hsize_t new_size[1] = {n};
  if (H5Dset_extent(dset.get(), new_size) < 0) fail("truncate", path, filename_);
}

void H5File::remove(const std::string& path) {
  silence_hdf5_errors();
  if (H5Ldelete(id_, path.c_str(), H5P_DEFAULT) < 0) fail("remove", path, filename_);
}

void H5File::remove_attribute(const std::string& object, const std::string& name) {
  silence_hdf5_errors();
  if (!path_exists(id_, object)) return;
  const htri_t present = H5Aexists_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT);
  if (present > 0 && H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT) < 0)
    fail("remove attribute", object + "@" + name, filename_);
}

void H5File::sync() {
  flush();
  const int fd = ::open(filename_.c_str(), O_RDONLY);
  const bool ok = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!ok) fail("sync", "/", filename_);
}

void H5File::close() {
  silence_hdf5_errors();
  const hid_t id = id_;
  id_ = -1;
  if (id >= 0 && H5Fclose(id) < 0) fail("close", "/", filename_);
}

void H5File::flush() {
  silence_hdf5_errors();
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) fail("flush", "/", filename_);
}

namespace {

// Names end up in XML attributes and text; escape the few characters XML reserves.
std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void write_xdmf(const std::string& xmf_filename, const std::string& h5_filename, const std::vector<XdmfGrid>& grids) {
  const std::string h5_name = xml_escape(std::filesystem::path(h5_filename).filename().string());

  std::ostringstream x;
  // Round-trip precision, so ParaView sees exactly the times and coordinates in the file.
  x.precision(std::numeric_limits<double>::max_digits10);
  x << "<?xml version=\"1.0\" ?>\n"
    << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"2.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto uniform_grid = [&](const XdmfGrid& g, const std::string& indent) {
    std::string group_path = g.group;
    while (group_path.size() > 1 && group_path.back() == '/') group_path.pop_back();  // avoid "//field"
    const std::string group = xml_escape(group_path);
    const std::string name = xml_escape(std::filesystem::path(group_path).filename().string());
    // A one-node-thick 3-D mesh, not a 2DCoRectMesh: ParaView's XDMF readers (xdmf2 and
    // Xdmf3, checked with 5.11) put a 2-D mesh's axes on VTK y (nx) and z (ny), so the
    // field would lie in the y-z plane. XDMF lists dimensions, origin and spacing
    // slowest-varying axis first (z y x); z is the single layer at 0.
    const std::string dims = "1 " + std::to_string(g.ny) + " " + std::to_string(g.nx);
    x << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << indent << "  <Time Value=\"" << g.time << "\"/>\n"
      << indent << "  <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << dims << "\"/>\n"
      << indent << "  <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      << indent << "    <DataItem Name=\"Origin\" Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">"
      << 0.0 << " " << g.origin_y << " " << g.origin_x << "</DataItem>\n"
      << indent << "    <DataItem Name=\"Spacing\" Format=\"XML\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"3\">"
      << g.spacing << " " << g.spacing << " " << g.spacing << "</DataItem>\n"
      << indent << "  </Geometry>\n";
    // The datasets stay 2-D (ny, nx) in the HDF5 file; their DataItems declare the mesh's
    // "1 ny nx" (same values, same order), which both readers accept for a whole-grid read.
    // (xdmf2's sub-extent reads, its Stride option or a parallel pvserver, reject the rank
    // mismatch; Xdmf3, ParaView's default for .xmf, does not sub-extent.)
    for (const std::string& field : g.fields) {
      const std::string f = xml_escape(field);
      x << indent << "  <Attribute Name=\"" << f << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << indent << "    <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << dims
        << "\">" << h5_name << ":" << group << "/" << f << "</DataItem>\n"
        << indent << "  </Attribute>\n";
    }
    x << indent << "</Grid>\n";
  };
  // Consecutive grids of one time (the levels of a refined grid) form a spatial collection.
  for (std::size_t k = 0; k < grids.size();) {
    std::size_t end = k + 1;
    while (end < grids.size() && grids[end].time == grids[k].time) ++end;
    if (end - k == 1) {
      uniform_grid(grids[k], "      ");
    } else {
      x << "      <Grid Name=\"levels_" << k << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        << "        <Time Value=\"" << grids[k].time << "\"/>\n";
      for (std::size_t j = k; j < end; ++j) uniform_grid(grids[j], "        ");
      x << "      </Grid>\n";
    }
    k = end;
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";

  // Written under a temporary name and renamed, so a reader (or a crash mid-write) never
  // sees a truncated sidecar: rename within one directory replaces the old file atomically.
  const std::string tmp = xmf_filename + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << x.str();
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error("cannot write XDMF file '" + xmf_filename + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, xmf_filename, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot write XDMF file '" + xmf_filename + "': " + ec.message());
  }
}

}  // namespace lbstall::io
