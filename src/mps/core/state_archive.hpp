#pragma once
/// The bytes of a run's state, for checkpoints: every object that a step reads from one step to the next
/// writes itself into a StateWriter and reads itself back from a StateReader, section by section, in the
/// same order. Values are stored as their bytes (a checkpoint is read back by the same build on the same
/// kind of machine: the header of the checkpoint file says which), so that a resumed run continues from the
/// very bits it stopped at.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mps {

/// Types stored as their bytes: trivially copyable ones, and fixed-size Eigen vectors and matrices (plain
/// arrays of their scalars, though Eigen gives them copy constructors of their own).
template <class T>
constexpr bool stored_as_bytes() {
  if constexpr (std::is_trivially_copyable_v<T>) {
    return true;
  } else if constexpr (requires {
                         T::SizeAtCompileTime;
                         typename T::Scalar;
                       }) {
    return T::SizeAtCompileTime > 0 && sizeof(T) == T::SizeAtCompileTime * sizeof(typename T::Scalar) &&
           std::is_trivially_copyable_v<typename T::Scalar>;
  } else {
    return false;
  }
}

/// A checkpoint that cannot be read: damaged, cut short, or written for another run.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  /// Starts a section: the reader checks that it meets the same name there.
  void section(std::string_view name) { put_string(std::string(name)); }

  template <class T>
  void put(const T& value) {
    static_assert(stored_as_bytes<T>());
    const auto* b = reinterpret_cast<const char*>(&value);
    bytes_.append(b, sizeof(T));
  }

  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(stored_as_bytes<T>());
    put<std::uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }

  void put_string(const std::string& text) {
    put<std::uint64_t>(text.size());
    bytes_.append(text);
  }

  const std::string& bytes() const { return bytes_; }
  std::string release() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class StateReader {
 public:
  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  /// Throws StateError unless the next section is `name`.
  void section(std::string_view name) {
    const std::string found = get_string();
    if (found != name)
      throw StateError("the checkpoint is damaged or of another version (expected its section '" +
                       std::string(name) + "', found '" + found.substr(0, 40) + "')");
  }

  template <class T>
  T get() {
    static_assert(stored_as_bytes<T>());
    T value;
    std::memcpy(static_cast<void*>(&value), take(sizeof(T)), sizeof(T));
    return value;
  }

  template <class T>
  void get(T& value) {
    value = get<T>();
  }

  template <class T>
  void get_vector(std::vector<T>& values) {
    static_assert(stored_as_bytes<T>());
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / (sizeof(T) > 0 ? sizeof(T) : 1)) throw cut_short();
    values.resize(n);
    std::memcpy(static_cast<void*>(values.data()), take(n * sizeof(T)), n * sizeof(T));
  }

  std::string get_string() {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size() - at_) throw cut_short();
    const char* b = take(n);
    return std::string(b, n);
  }

  /// True when every byte has been read.
  bool done() const { return at_ == bytes_.size(); }

 private:
  static StateError cut_short() { return StateError("the checkpoint is damaged (it ends too early)"); }

  const char* take(std::size_t n) {
    if (n > bytes_.size() - at_) throw cut_short();
    const char* b = bytes_.data() + at_;
    at_ += n;
    return b;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace mps
