// lbm/io: the byte image of a run's state for checkpoints (cases/driver/checkpoint.hpp). Each
// stateful object writes its members with a StateWriter and reads them back, in the same
// order, with a StateReader; sections named by the writer are checked by the reader, and
// every read is bounds-checked, so a truncated, corrupted or foreign image is a
// StateError naming where it stopped making sense, never a wrong run or a crash.
// Raw bytes of trivially copyable values: an image is read back by the same binary on the
// same machine (cases check the code version and configuration before reading one).
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace lbstall::io {

struct StateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&v, sizeof v);
  }
  template <typename T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    put_array(v.data(), v.size());
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  template <typename T>
  void put_array(const T* data, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(data, count * sizeof(T));
  }
  // A marker the reader checks: where images of two layouts part, the error says so.
  void section(std::string_view name) { put(std::string(name)); }

  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
  }
  std::vector<unsigned char> bytes_;
};

class StateReader {
 public:
  StateReader(const unsigned char* data, std::size_t size) : p_(data), left_(size) {}
  explicit StateReader(const std::vector<unsigned char>& v) : StateReader(v.data(), v.size()) {}

  template <typename T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&v, sizeof v);
  }
  template <typename T>
  T get() {
    T v;
    get(v);
    return v;
  }
  template <typename T>
  void get(std::vector<T>& v) {
    v.resize(count(sizeof(T)));
    get_array(v.data(), v.size());
  }
  void get(std::string& s) {
    s.resize(count(1));
    raw(s.data(), s.size());
  }
  template <typename T>
  void get_array(T* data, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(data, n * sizeof(T));
  }
  // An array of known length (the reader's own layout), refused if the image's differs.
  template <typename T>
  void get_exact(std::vector<T>& v, std::size_t expected, std::string_view what) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n != expected)
      throw StateError("state image: " + std::string(what) + " holds " + std::to_string(n) + " values, this run " +
                       std::to_string(expected));
    v.resize(expected);
    get_array(v.data(), v.size());
  }
  void section(std::string_view name) {
    std::string got;
    try {
      get(got);
    } catch (const StateError&) {
      throw StateError("state image: truncated before section '" + std::string(name) + "'");
    }
    if (got != name)
      throw StateError("state image: expected section '" + std::string(name) + "', found something else");
  }
  // Everything read: a longer image is from a different layout.
  void finish() const {
    if (left_ != 0) throw StateError("state image: " + std::to_string(left_) + " bytes left over");
  }

 private:
  std::size_t count(std::size_t element) {
    const std::uint64_t n = get<std::uint64_t>();
    if (element > 0 && n > left_ / element) throw StateError("state image: truncated (array longer than what is left)");
    return static_cast<std::size_t>(n);
  }
  void raw(void* out, std::size_t n) {
    if (n > left_) throw StateError("state image: truncated");
    if (n > 0) std::memcpy(out, p_, n);
    p_ += n;
    left_ -= n;
  }
  const unsigned char* p_;
  std::size_t left_;
};

}  // namespace lbstall::io
