// opencv_kernels (opencv_kernels.h): dlopen of the OpenCV module, once per process.
#include "opencv_kernels.h"

#include <dlfcn.h>

#include <cstdlib>
#include <string>

namespace basso::detail {

Result<const OpenCvKernels*> opencv_kernels() {
  static const Result<const OpenCvKernels*> loaded = []() -> Result<const OpenCvKernels*> {
    const char* chosen = std::getenv("BASSO_OPENCV_MODULE");
    const std::string path = chosen != nullptr && *chosen != '\0' ? chosen : BASSO_OPENCV_MODULE;
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: kept to exit
    if (module == nullptr) {
      const char* why = dlerror();
      return fail(
          ErrorCode::unsupported,
          std::string("line drawing needs basso's OpenCV module, which cannot be loaded: ") +
              (why != nullptr ? why : "unknown error"),
          path);
    }
    using Entry = const OpenCvKernels* (*)();
    auto* entry = reinterpret_cast<Entry>(dlsym(module, kOpenCvKernelsSymbol));
    if (entry == nullptr)
      return fail(ErrorCode::unsupported,
                  std::string("the OpenCV module has no ") + kOpenCvKernelsSymbol, path);
    return entry();
  }();
  return loaded;
}

}  // namespace basso::detail
