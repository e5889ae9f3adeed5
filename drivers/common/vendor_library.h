#pragma once

#include <initializer_list>
#include <string>

namespace pilesafe::drivers {

/// A vendor SDK loaded at run time (dlopen), for devices whose libraries are not in Debian.
class VendorLibrary {
 public:
  /// @throws DeviceError naming the file, `needed_for` and the loader's reason when it cannot
  /// be loaded.
  VendorLibrary(const std::string& file, const std::string& needed_for);
  ~VendorLibrary();
  VendorLibrary(const VendorLibrary&) = delete;
  VendorLibrary& operator=(const VendorLibrary&) = delete;

  /// The function under the first of `names` the library exports (a C name, then C++ manglings).
  /// @throws DeviceError naming the library and the function when it exports none of them.
  template <class Function>
  Function* Get(std::initializer_list<const char*> names) const {
    return reinterpret_cast<Function*>(Symbol(names));
  }

  const std::string& file() const { return file_; }

 private:
  void* Symbol(std::initializer_list<const char*> names) const;

  std::string file_;
  void* handle_ = nullptr;
};

}  // namespace pilesafe::drivers
