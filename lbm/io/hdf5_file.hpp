// lbm/io: a small RAII wrapper over the HDF5 C API, just what lbstall's run files need
// (groups, attributes, 1-D and 2-D datasets, appendable 1-D time series), and the XDMF
// sidecar that lets ParaView open the 2-D fields. Layout of a run file: DESIGN.md §6.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lbstall::io {

// An HDF5 file: created (truncating any old file), reopened to continue writing, or opened
// read-only. Paths are absolute HDF5 paths ("/snapshots/000010/rho"); missing parent groups
// are created on demand. Every call throws std::runtime_error naming the path on failure.
//
// Crash safety of files written (issue: a run killed with SIGKILL leaves a readable file).
// HDF5 1.10 has no journal: the file on disk is consistent after flush(), and becomes
// inconsistent only if metadata changed since reaches the disk partly. Two settings keep
// everything between two flushes off the structures the last flush wrote: metadata-cache
// evictions are off (dirty metadata reaches the disk only in flush() or close), and file
// space is never reused (free-space strategy NONE: whatever the last flushed metadata
// points at stays untouched; new data and metadata go past its end). A kill between
// flushes then leaves the file as of the last flush plus unreferenced bytes; only a kill
// during a flush itself (milliseconds) can leave it damaged.
class H5File {
 public:
  enum class Mode { create, append, read };
  explicit H5File(const std::string& filename, Mode mode = Mode::create);
  ~H5File();
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  const std::string& filename() const { return filename_; }

  void create_group(const std::string& path);  // no-op if it exists
  bool exists(const std::string& path) const;

  // Attributes on a group or dataset ("/" is the root). Overwrites an existing attribute.
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name,
                     const std::vector<double>& value);

  // Datasets, stored as float64 (2-D: row-major, ny rows of nx values, row y = 0 first).
  void write(const std::string& path, const std::vector<double>& values);
  void write_2d(const std::string& path, const double* values, std::size_t ny, std::size_t nx);

  // Appendable, chunked 1-D float64 dataset (for /timeseries): created on first append.
  void append(const std::string& path, double value);

  // An opaque byte array (uint8), and reading one back.
  void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes);
  std::vector<unsigned char> read_bytes(const std::string& path) const;
  // A float64 dataset of any shape, flattened.
  std::vector<double> read(const std::string& path) const;
  // Attributes; false if the attribute is missing, throws if it has another type.
  bool get_attribute(const std::string& object, const std::string& name, std::string& value) const;
  bool get_attribute(const std::string& object, const std::string& name, double& value) const;
  bool get_attribute(const std::string& object, const std::string& name, std::int64_t& value) const;
  // The names in a group (sorted by name).
  std::vector<std::string> children(const std::string& group) const;
  // Shortens an appendable 1-D dataset to its first n values (n <= its length).
  void truncate(const std::string& path, std::size_t n);
  void remove(const std::string& path);
  void remove_attribute(const std::string& object, const std::string& name);  // no-op if missing

  void flush();
  // flush() and then the operating system's buffers to the disk (fsync): what a checkpoint
  // written next may rely on after a power loss.
  void sync();
  // Closes now, throwing if the last writes fail (the destructor cannot report them).
  void close();

 private:
  std::string filename_;
  std::int64_t id_ = -1;  // hid_t
};

// One 2-D uniform-grid snapshot for the XDMF sidecar: its HDF5 group, time, the node
// origin and spacing, the grid size, and the dataset names inside the group.
struct XdmfGrid {
  std::string group;  // e.g. "/snapshots/000010"
  double time = 0;
  double origin_x = 0, origin_y = 0, spacing = 1;
  std::size_t nx = 0, ny = 0;
  std::vector<std::string> fields;  // e.g. {"rho", "ux", "uy", "vorticity"}
};

// Writes an XDMF 2 file next to the HDF5 file: a temporal collection of one-node-thick
// 3DCoRectMesh grids (a 2DCoRectMesh lands in ParaView's y-z plane; checked with ParaView
// 5.11's xdmf2 and Xdmf3 readers, which place these in the x-y plane) with node-centred scalar attributes referencing h5_filename (stored
// by its base name, so the pair can be moved together).
void write_xdmf(const std::string& xmf_filename, const std::string& h5_filename,
                const std::vector<XdmfGrid>& grids);

}  // namespace lbstall::io
