#include "host/device/top_call.hpp"

namespace lmhls::device {

TransferBytes transfer_bytes(const TopCall& call) {
  TransferBytes t;
  for (const TopArg& a : call.args) {
    if (a.kind == TopArg::Kind::kIn) t.to_device += static_cast<long>(a.bytes);
    if (a.kind == TopArg::Kind::kOut || (a.kind == TopArg::Kind::kResident && a.read_back))
      t.from_device += static_cast<long>(a.bytes);
  }
  return t;
}

}  // namespace lmhls::device
