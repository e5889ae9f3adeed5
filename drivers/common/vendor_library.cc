#include "drivers/common/vendor_library.h"

#include <dlfcn.h>

#include <fmt/format.h>

#include "drivers/common/frame_source.h"

namespace pilesafe::drivers {

VendorLibrary::VendorLibrary(const std::string& file, const std::string& needed_for) : file_(file) {
  handle_ = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw DeviceError(
        fmt::format("{} cannot be loaded ({}): {} needs it; it is not in Debian: install the vendor's "
                    "SDK, or name its library in the config (camera.library), or use backend \"sim\"",
                    file, why ? why : "no reason given", needed_for));
  }
}

VendorLibrary::~VendorLibrary() { dlclose(handle_); }

void* VendorLibrary::Symbol(std::initializer_list<const char*> names) const {
  for (const char* name : names) {
    if (void* symbol = dlsym(handle_, name)) return symbol;
  }
  throw DeviceError(fmt::format("{} has no function {} (another version of the SDK?)", file_, *names.begin()));
}

}  // namespace pilesafe::drivers
