#include "host/device/backend.hpp"

#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"

namespace lmhls::device {

const char* backend_name(Backend b) {
  switch (b) {
    case Backend::kTemplate: return "template";
    case Backend::kCsim: return "csim";
    case Backend::kXrt: return "xrt";
  }
  return "template";
}

Backend parse_backend(const std::string& text) {
  if (text == "template") return Backend::kTemplate;
  if (text == "csim") return Backend::kCsim;
  if (text == "xrt") return Backend::kXrt;
  fail(ExitCode::kUsage, "--backend '" + printable(text) + "': expected template, csim or xrt");
}

bool xrt_available() {
#ifdef LMHLS_HAVE_XRT
  return true;
#else
  return false;
#endif
}

}  // namespace lmhls::device
