#include "host/common/errors.hpp"

namespace lmhls {

void fail(ExitCode code, const std::string& message) { throw UserError(code, message); }

}  // namespace lmhls
