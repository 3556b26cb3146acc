// Unit test of lbm/io: writes a run-like file through H5File, reads it back with the plain
// HDF5 C API (so the check does not trust the wrapper) and compares values bit for bit;
// no tolerance is needed because float64 goes to disk and back without conversion.
#include "lbm/io/hdf5_file.hpp"
#include "lbm/io/state.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using lbstall::io::H5File;

namespace {

// A fresh directory per test, removed afterwards; the pid and clock make concurrent runs
// (e.g. ctest -j) not collide.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("lbstall_test_io_" + std::to_string(::getpid()) + "_" + std::to_string(ticks));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

// Minimal read-only access for the checks, independent of the code under test.
struct Reader {
  explicit Reader(const fs::path& file) : id(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~Reader() {
    if (id >= 0) H5Fclose(id);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Reads a whole float64 dataset and its shape.
  std::vector<double> dataset(const std::string& path, std::vector<hsize_t>& dims) const {
    hid_t d = H5Dopen2(id, path.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    const int rank = H5Sget_simple_extent_ndims(s);
    dims.assign(rank > 0 ? rank : 0, 0);
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
    if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(s);
    H5Dclose(d);
    return v;
  }

  // Attribute of any numeric type/shape, converted to double.
  std::vector<double> attr_doubles(const std::string& obj, const std::string& name) const {
    hid_t a = H5Aopen_by_name(id, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    hid_t s = H5Aget_space(a);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
    if (!v.empty()) H5Aread(a, H5T_NATIVE_DOUBLE, v.data());
    H5Sclose(s);
    H5Aclose(a);
    return v;
  }

  std::int64_t attr_int64(const std::string& obj, const std::string& name) const {
    hid_t a = H5Aopen_by_name(id, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    std::int64_t v = 0;
    H5Aread(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    return v;
  }

  // Also reports whether the stored type is a variable-length string (what h5py reads as str).
  std::string attr_string(const std::string& obj, const std::string& name, bool& is_vlen) const {
    hid_t a = H5Aopen_by_name(id, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    hid_t t = H5Aget_type(a);
    is_vlen = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0;
    std::string out;
    if (is_vlen) {
      char* text = nullptr;
      H5Aread(a, t, &text);
      out = text ? text : "";
      H5free_memory(text);
    }
    H5Tclose(t);
    H5Aclose(a);
    return out;
  }

  hid_t id;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_F(IoTest, WritesAttributesDatasetsAndTimeSeries) {
  const fs::path file = dir_ / "run.h5";
  // Values chosen to expose any float32 round trip or truncation: 0.1 and 1/3 are not
  // representable in float32, 1e-300 underflows it, 2^53+1 does not fit a double.
  const double third = 1.0 / 3.0;
  const std::int64_t big = (std::int64_t{1} << 53) + 1;
  const std::vector<double> vec = {1.5, -2.25, 1e-300, third};
  const std::vector<double> s_values = {0.0, 0.1, third, -7.0, std::numeric_limits<double>::max()};
  const std::size_t ny = 3, nx = 4;
  std::vector<double> field(ny * nx);
  for (std::size_t y = 0; y < ny; ++y)
    for (std::size_t x = 0; x < nx; ++x) field[y * nx + x] = 10.0 * y + x + 0.1;

  {
    H5File f(file.string());
    EXPECT_EQ(f.filename(), file.string());
    f.set_attribute("/", "reynolds", 0.1);
    f.set_attribute("/", "steps", big);
    f.set_attribute("/", "collision", std::string("kbc"));
    f.set_attribute("/", "origin", vec);
    f.set_attribute("/", "empty", std::vector<double>{});
    // Overwrites, including with a different type and shape.
    f.set_attribute("/", "version", std::string("old"));
    f.set_attribute("/", "version", std::string("0.1.0-g1234567"));
    f.set_attribute("/", "tau", 0.6);
    f.set_attribute("/", "tau", std::vector<double>{0.55, 0.5});

    f.write("/surface/000001/s", s_values);  // two missing parent groups
    f.write_2d("/snapshots/000010/rho", field.data(), ny, nx);
    f.set_attribute("/snapshots/000010", "t", 2.5);
    f.set_attribute("/snapshots/000010/rho", "units", std::string("rho_inf"));  // on a dataset
    f.set_attribute("/events", "t_trigger", std::numeric_limits<double>::quiet_NaN());  // new group

    for (int i = 0; i < 5; ++i) f.append("/timeseries/t", 0.1 * i);
    f.append("/timeseries/cl", -1.0);

    f.create_group("/snapshots");  // exists already: must be a no-op
    f.create_group("/a/b/c");
    EXPECT_TRUE(f.exists("/"));
    EXPECT_TRUE(f.exists("/a/b/c"));
    EXPECT_TRUE(f.exists("/snapshots/000010/rho"));
    EXPECT_FALSE(f.exists("/snapshots/000011"));
    EXPECT_FALSE(f.exists("/nope/deeper/still"));
    EXPECT_FALSE(f.exists("/snapshots/000010/rho/child"));  // below a dataset

    // Failures are exceptions naming the path, with HDF5's own stack trace suppressed.
    ::testing::internal::CaptureStderr();
    try {
      f.write("/snapshots/000010/rho/child", {1.0});
      ADD_FAILURE() << "writing below a dataset did not throw";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/snapshots/000010/rho/child"), std::string::npos) << e.what();
    }
    EXPECT_THROW(f.write("/surface/000001/s", {1.0}), std::runtime_error);  // no silent overwrite
    EXPECT_THROW(f.append("/snapshots/000010/rho", 1.0), std::runtime_error);  // 2-D, not a series
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    f.flush();
  }

  Reader r(file);
  ASSERT_GE(r.id, 0) << "output file cannot be reopened";

  EXPECT_EQ(r.attr_doubles("/", "reynolds"), std::vector<double>{0.1});
  EXPECT_EQ(r.attr_int64("/", "steps"), big);
  bool vlen = false;
  EXPECT_EQ(r.attr_string("/", "collision", vlen), "kbc");
  EXPECT_TRUE(vlen);
  EXPECT_EQ(r.attr_string("/", "version", vlen), "0.1.0-g1234567");
  EXPECT_EQ(r.attr_doubles("/", "origin"), vec);
  EXPECT_TRUE(r.attr_doubles("/", "empty").empty());
  EXPECT_EQ(r.attr_doubles("/", "tau"), (std::vector<double>{0.55, 0.5}));
  EXPECT_EQ(r.attr_doubles("/snapshots/000010", "t"), std::vector<double>{2.5});
  EXPECT_EQ(r.attr_string("/snapshots/000010/rho", "units", vlen), "rho_inf");
  const std::vector<double> trig = r.attr_doubles("/events", "t_trigger");
  ASSERT_EQ(trig.size(), 1u);
  EXPECT_TRUE(std::isnan(trig[0]));

  std::vector<hsize_t> dims;
  EXPECT_EQ(r.dataset("/surface/000001/s", dims), s_values);
  EXPECT_EQ(dims, std::vector<hsize_t>{s_values.size()});

  // Row-major (ny, nx): element [y][x] must be the value written at y*nx + x.
  EXPECT_EQ(r.dataset("/snapshots/000010/rho", dims), field);
  EXPECT_EQ(dims, (std::vector<hsize_t>{ny, nx}));

  std::vector<double> t_expected;
  for (int i = 0; i < 5; ++i) t_expected.push_back(0.1 * i);
  EXPECT_EQ(r.dataset("/timeseries/t", dims), t_expected);
  EXPECT_EQ(dims, std::vector<hsize_t>{5});
  EXPECT_EQ(r.dataset("/timeseries/cl", dims), std::vector<double>{-1.0});

  // The series must stay appendable: chunked with an unlimited maximum size.
  hid_t d = H5Dopen2(r.id, "/timeseries/t", H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  hsize_t maxdim = 0;
  H5Sget_simple_extent_dims(s, nullptr, &maxdim);
  EXPECT_EQ(maxdim, H5S_UNLIMITED);
  hid_t dcpl = H5Dget_create_plist(d);
  EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
  H5Pclose(dcpl);
  H5Sclose(s);
  H5Dclose(d);
}

TEST_F(IoTest, UnwritablePathThrows) {
  ::testing::internal::CaptureStderr();
  try {
    H5File f("/nonexistent_dir/x.h5");
    ADD_FAILURE() << "creating a file in a missing directory did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.h5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_THROW(lbstall::io::write_xdmf("/nonexistent_dir/x.xmf", "x.h5", {}), std::runtime_error);
}

TEST_F(IoTest, XdmfReferencesGridsTimesAndDatasets) {
  lbstall::io::XdmfGrid a;
  a.group = "/snapshots/000010";
  a.time = 0.25;
  a.origin_x = -1.5;
  a.origin_y = -0.75;
  a.spacing = 0.125;
  a.nx = 4;
  a.ny = 3;
  a.fields = {"rho", "vorticity"};
  lbstall::io::XdmfGrid b = a;
  b.group = "/snapshots/000020";
  b.time = 0.5;

  const fs::path xmf = dir_ / "run.xmf";
  // The HDF5 file is referenced by base name only, whatever directory it is given with.
  lbstall::io::write_xdmf(xmf.string(), (dir_ / "run.h5").string(), {a, b});
  const std::string text = slurp(xmf);

  for (const char* expected : {
           "<Xdmf Version=\"2.0\">",
           "GridType=\"Collection\" CollectionType=\"Temporal\"",
           // One-node-thick 3-D mesh (a 2DCoRectMesh lands in ParaView's y-z plane),
           // axes slowest first: z y x.
           "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 3 4\"/>",
           "GeometryType=\"ORIGIN_DXDYDZ\"",
           "Dimensions=\"3\">0 -0.75 -1.5</DataItem>",  // origin z y x
           "Dimensions=\"3\">0.125 0.125 0.125</DataItem>",
           "<Time Value=\"0.25\"/>",
           "<Time Value=\"0.5\"/>",
           "Center=\"Node\"",
           // The HDF5 dataset is 2-D (3, 4); its DataItem declares the mesh's 1 x 3 x 4.
           "Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"1 3 4\">run.h5:/snapshots/000010/rho<",
           ">run.h5:/snapshots/000020/vorticity<",
       }) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << text;
  }
  EXPECT_EQ(text.find("2DCoRectMesh"), std::string::npos) << text;
  EXPECT_EQ(text.find(dir_.string()), std::string::npos) << "absolute path leaked into the XDMF file";
  EXPECT_FALSE(fs::exists(xmf.string() + ".tmp"));
}

TEST_F(IoTest, ReopensReadsBackTruncatesAndRemovesForRestarts) {
  // What a restart does to a run file (cases/driver/checkpoint.cpp resume_run_file): reopen it,
  // read attributes and series back, cut a series, remove groups and attributes, append.
  const fs::path file = dir_ / "run.h5";
  {
    H5File f(file.string());
    for (int k = 0; k < 5; ++k) f.append("/timeseries/t", 0.5 * k);
    f.set_attribute("/", "configuration", std::string("--n 8\n"));
    f.set_attribute("/", "diverged_at", 1.25);
    f.write_bytes("/state", {1, 2, 255});
    f.create_group("/snapshots/000003");
  }
  H5File f(file.string(), H5File::Mode::append);
  std::string config;
  double t = 0;
  std::int64_t missing = 0;
  EXPECT_TRUE(f.get_attribute("/", "configuration", config));
  EXPECT_EQ(config, "--n 8\n");
  EXPECT_TRUE(f.get_attribute("/", "diverged_at", t));
  EXPECT_EQ(t, 1.25);
  EXPECT_FALSE(f.get_attribute("/", "nothing", missing));
  EXPECT_THROW(f.get_attribute("/", "configuration", t), std::runtime_error);  // a string, not a number
  EXPECT_EQ(f.read_bytes("/state"), (std::vector<unsigned char>{1, 2, 255}));
  EXPECT_THROW(f.read("/state"), std::runtime_error);  // bytes, not float64
  f.truncate("/timeseries/t", 3);
  EXPECT_THROW(f.truncate("/timeseries/t", 4), std::runtime_error);
  f.append("/timeseries/t", 9.0);
  EXPECT_EQ(f.read("/timeseries/t"), (std::vector<double>{0, 0.5, 1.0, 9.0}));
  EXPECT_EQ(f.children("/snapshots"), std::vector<std::string>{"000003"});
  f.remove("/snapshots/000003");
  f.remove_attribute("/", "diverged_at");
  f.remove_attribute("/", "diverged_at");  // a no-op when missing
  EXPECT_FALSE(f.exists("/snapshots/000003"));
  EXPECT_FALSE(f.get_attribute("/", "diverged_at", t));
  f.close();
  EXPECT_THROW(H5File((dir_ / "none.h5").string(), H5File::Mode::read), std::runtime_error);
}

TEST(StateImage, RoundTripsAndRefusesTruncatedOrForeignImages) {
  lbstall::io::StateWriter w;
  w.section("part");
  w.put(std::int32_t(7));
  w.put(std::vector<double>{1.5, -2});
  w.put(std::string("text"));
  lbstall::io::StateReader r(w.bytes());
  r.section("part");
  EXPECT_EQ(r.get<std::int32_t>(), 7);
  std::vector<double> v;
  r.get(v);
  EXPECT_EQ(v, (std::vector<double>{1.5, -2}));
  EXPECT_EQ(r.get<std::string>(), "text");
  EXPECT_NO_THROW(r.finish());
  // Another section name, a cut image, a length prefix larger than the image, leftovers.
  lbstall::io::StateReader other(w.bytes());
  EXPECT_THROW(other.section("grid"), lbstall::io::StateError);
  for (std::size_t cut = 0; cut < w.bytes().size(); ++cut) {
    lbstall::io::StateReader c(w.bytes().data(), cut);
    EXPECT_THROW(
        {
          c.section("part");
          c.get<std::int32_t>();
          std::vector<double> x;
          c.get(x);
          c.get<std::string>();
        },
        lbstall::io::StateError)
        << cut;
  }
  lbstall::io::StateWriter huge;
  huge.put(std::uint64_t(1) << 60);
  lbstall::io::StateReader h(huge.bytes());
  std::vector<double> x;
  EXPECT_THROW(h.get(x), lbstall::io::StateError);  // refused before any allocation
  lbstall::io::StateReader left(w.bytes());
  left.section("part");
  EXPECT_THROW(left.finish(), lbstall::io::StateError);
}
