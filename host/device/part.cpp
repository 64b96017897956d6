#include "host/device/part.hpp"

#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"

namespace lmhls::device {

PartSpec part_spec(Part p) {
  return p == Part::kU55c ? part_spec_of<AlveoU55cMemory>() : part_spec_of<Kc705Memory>();
}

const char* part_name(Part p) { return part_spec(p).name; }

Part parse_part(const std::string& text) {
  if (text == Kc705Memory::kName) return Part::kKc705;
  if (text == AlveoU55cMemory::kName) return Part::kU55c;
  fail(ExitCode::kUsage, std::string("--part: expected kc705 or u55c, got '") + printable(text) + "'");
}

}  // namespace lmhls::device
