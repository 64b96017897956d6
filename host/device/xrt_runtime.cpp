#include "host/device/xrt_runtime.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"

#ifdef LMHLS_HAVE_XRT
#include <xrt/xclbin.h>
#include <experimental/xrt_system.h>
#include <experimental/xrt_xclbin.h>
#include <xrt/xrt_bo.h>
#include <xrt/xrt_device.h>
#include <xrt/xrt_kernel.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <vector>
#endif

namespace lmhls::device {
namespace {

[[noreturn]] void unavailable(const std::string& what) { fail(ExitCode::kDeviceUnavailable, "--backend xrt: " + what); }

void check_xclbin_file(const DeviceOptions& options) {
  if (options.xclbin.empty()) unavailable("no --xclbin given (the FPGA binary holding the top, docs/deploy.md)");
  std::ifstream f(options.xclbin, std::ios::binary);
  if (!f) unavailable(printable(options.xclbin) + ": no such xclbin (cannot open the file)");
}

}  // namespace

#ifndef LMHLS_HAVE_XRT

namespace {
[[noreturn]] void no_backend() {
  unavailable("this build has no XRT backend: libxrt-dev was not found when it was configured "
              "(scripts/setup.sh installs it; then rebuild)");
}
}  // namespace

void check_xclbin(const DeviceOptions& options, const TopCall&) {
  check_xclbin_file(options);
  no_backend();
}

std::vector<std::string> xrt_devices() { no_backend(); }

void run_on_xrt(const DeviceOptions&, TopCall&) { no_backend(); }

void check_shared_banks(const DeviceOptions& options, const std::vector<SharedArgument>&) {
  check_xclbin_file(options);
  no_backend();
}

std::vector<SharedBank> banks_shared_within_kernels(const DeviceOptions& options) {
  check_xclbin_file(options);
  no_backend();
}

std::vector<std::string> xclbin_kernels(const DeviceOptions& options) {
  check_xclbin_file(options);
  no_backend();
}

void release_resident(std::uint64_t) {}

#else

namespace {

// The control register of the top's return value in the HLS AXI4-Lite map: ap_ctrl at 0x00, the interrupt
// registers at 0x04-0x0c, ap_return at 0x10 (UG1399, "S_AXILITE Control Register Map").
constexpr std::uint32_t kApReturnOffset = 0x10;

std::string what_of(const std::exception& e) { return printable(e.what(), 160); }

// The kernel's description in the xclbin: its arguments and the banks they connect to.
xrt::xclbin::kernel kernel_in(const xrt::xclbin& bin, const DeviceOptions& options, const TopCall& call) {
  for (const xrt::xclbin::kernel& k : bin.get_kernels())
    if (k.get_name() == call.top) return k;
  std::string names;
  for (const xrt::xclbin::kernel& k : bin.get_kernels()) names += (names.empty() ? "" : ", ") + k.get_name();
  unavailable(printable(options.xclbin) + " has no kernel " + call.top + " (it has: " +
              (names.empty() ? std::string("none") : printable(names, 200)) + ")");
}

void check_arguments(const xrt::xclbin::kernel& k, const DeviceOptions& options, const TopCall& call) {
  const std::vector<xrt::xclbin::arg> args = k.get_args();
  if (args.size() != call.args.size())
    unavailable("kernel " + call.top + " in " + printable(options.xclbin) + " has " + std::to_string(args.size()) +
                " arguments, the shipped top " + std::to_string(call.args.size()) + " (built from another top?)");
  for (std::size_t i = 0; i < args.size(); ++i) {
    const TopArg& a = call.args[i];
    const std::vector<xrt::xclbin::mem> mems = args[i].get_mems();
    if (a.kind == TopArg::Kind::kScalar) continue;
    if (mems.empty())
      unavailable("argument " + std::string(a.name) + " of kernel " + call.top +
                  " is not connected to a memory bank in " + printable(options.xclbin) +
                  " (the Vitis kernel flow maps every array to m_axi; docs/deploy.md)");
    // An argument linked to a range of banks (sp=...:HBM[0:7]) may be described by the banks of the range,
    // by one group of their summed size, or by both: it holds the larger of the largest one and the sum of
    // the others (a group's tag names a range, "HBM[0:7]").
    unsigned long long single = 0, members = 0;
    for (const xrt::xclbin::mem& m : mems) {
      const unsigned long long bytes = static_cast<unsigned long long>(m.get_size_kb()) * 1024ull;
      single = std::max(single, bytes);
      if (m.get_tag().find(':') == std::string::npos) members += bytes;
    }
    const unsigned long long bank_bytes = std::max(single, members);
    // A resident buffer lives whole in the banks of the arguments that use it.
    const std::size_t held = a.kind == TopArg::Kind::kResident ? a.resident_bytes : a.bytes;
    if (held > bank_bytes)
      unavailable("argument " + std::string(a.name) + " needs " + std::to_string(held) + " bytes, more than bank " +
                  printable(mems.front().get_tag()) + (mems.size() > 1 ? " and the others of its range hold (" : " holds (") +
                  std::to_string(bank_bytes) + ")");
  }
}

xrt::device open_device(unsigned index) {
  try {
    return xrt::device(index);
  } catch (const std::exception& e) {
    const char* setup = std::getenv("XILINX_XRT");
    const std::string what = what_of(e);
    unavailable("no XRT device " + std::to_string(index) + ": " + what +
                (setup || what.find("XILINX_XRT") != std::string::npos
                     ? ""
                     : " (XILINX_XRT is not set: the runtime's setup script was not sourced)"));
  }
}

// The axlf container's header and section table against the file's size, before XRT parses it: XRT trusts
// them (a file that starts with the magic but is cut short is read past its end). Layout: xrt/xclbin.h.
void check_axlf_layout(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = f.tellg();
  const std::string name = printable(path);
  if (size < static_cast<std::streamoff>(sizeof(axlf)))
    unavailable(name + " is not an xclbin: " + std::to_string(size) + " bytes, less than the " +
                std::to_string(sizeof(axlf)) + "-byte xclbin header");
  axlf head;
  f.seekg(0);
  f.read(reinterpret_cast<char*>(&head), sizeof head);
  if (!f || std::memcmp(head.m_magic, "xclbin2", 8) != 0)
    unavailable(name + " is not an xclbin: it does not start with the magic xclbin2");
  if (head.m_header.m_length != static_cast<std::uint64_t>(size))
    unavailable(name + " is not a whole xclbin: its header gives " + std::to_string(head.m_header.m_length) +
                " bytes, the file has " + std::to_string(size));
  const std::uint64_t sections = head.m_header.m_numSections;
  const std::uint64_t table_end = offsetof(axlf, m_sections) + sections * sizeof(axlf_section_header);
  if (sections == 0 || sections > XCLBIN_MAX_NUM_SECTION || table_end > static_cast<std::uint64_t>(size))
    unavailable(name + " is not an xclbin: its section table (" + std::to_string(sections) +
                " sections) does not fit in the file");
  f.seekg(offsetof(axlf, m_sections));
  for (std::uint64_t k = 0; k < sections; ++k) {
    axlf_section_header sh;
    f.read(reinterpret_cast<char*>(&sh), sizeof sh);
    if (!f || sh.m_sectionOffset > static_cast<std::uint64_t>(size) ||
        sh.m_sectionSize > static_cast<std::uint64_t>(size) - sh.m_sectionOffset)
      unavailable(name + " is not an xclbin: section " + std::to_string(k) + " lies outside the file");
  }
}

// The file checked and parsed by XRT: no device needed.
xrt::xclbin parse_xclbin(const DeviceOptions& options) {
  check_xclbin_file(options);
  check_axlf_layout(options.xclbin);
  try {
    return xrt::xclbin(options.xclbin);
  } catch (const std::exception& e) {
    unavailable(printable(options.xclbin) + " is not an xclbin: " + what_of(e));
  }
}

xrt::xclbin read_xclbin(const DeviceOptions& options, const TopCall& call) {
  xrt::xclbin bin = parse_xclbin(options);
  check_arguments(kernel_in(bin, options, call), options, call);
  return bin;
}

}  // namespace

void check_xclbin(const DeviceOptions& options, const TopCall& call) { read_xclbin(options, call); }

std::vector<std::string> xclbin_kernels(const DeviceOptions& options) {
  std::vector<std::string> names;
  const xrt::xclbin bin = parse_xclbin(options);  // a range-for would destroy it before the loop
  for (const xrt::xclbin::kernel& k : bin.get_kernels()) names.push_back(k.get_name());
  return names;
}

void check_shared_banks(const DeviceOptions& options, const std::vector<SharedArgument>& pairs) {
  const xrt::xclbin bin = parse_xclbin(options);
  // The first bank of argument `arg` of kernel `top` into `tag`; false when the xclbin has neither or the
  // argument no bank.
  auto bank_of = [&](const std::string& top, const std::string& arg, std::string* tag) {
    for (const xrt::xclbin::kernel& k : bin.get_kernels()) {
      if (k.get_name() != top) continue;
      for (const xrt::xclbin::arg& a : k.get_args()) {
        if (a.get_name() != arg) continue;
        const std::vector<xrt::xclbin::mem> mems = a.get_mems();
        if (mems.empty()) return false;
        *tag = mems.front().get_tag();
        return true;
      }
    }
    return false;
  };
  for (const SharedArgument& p : pairs) {
    std::string written, read;
    if (!bank_of(p.writer_top, p.writer_arg, &written) || !bank_of(p.reader_top, p.reader_arg, &read)) continue;
    if (written != read)
      unavailable(p.reader_top + "." + p.reader_arg + " reads the " + p.what + " " + p.writer_top + "." +
                  p.writer_arg + " leaves on the board, but " + printable(options.xclbin) + " connects them to banks " +
                  printable(written, 32) + " and " + printable(read, 32) + ": connect both to one bank (docs/deploy.md)");
  }
}

std::vector<SharedBank> banks_shared_within_kernels(const DeviceOptions& options) {
  std::vector<SharedBank> out;
  const xrt::xclbin bin = parse_xclbin(options);  // alive while its kernels' descriptions are read
  for (const xrt::xclbin::kernel& k : bin.get_kernels()) {
    std::vector<SharedBank> banks;  // per bank of this kernel, its arguments, in the kernel's order
    for (const xrt::xclbin::arg& a : k.get_args()) {
      const std::vector<xrt::xclbin::mem> mems = a.get_mems();
      if (mems.empty()) continue;
      const std::string tag = mems.front().get_tag();
      auto it = std::find_if(banks.begin(), banks.end(), [&](const SharedBank& b) { return b.bank == tag; });
      if (it == banks.end()) it = banks.insert(banks.end(), SharedBank{k.get_name(), tag, {}});
      it->args.push_back(a.get_name());
    }
    for (SharedBank& b : banks)
      if (b.args.size() > 1) out.push_back(std::move(b));
  }
  return out;
}

std::vector<std::string> xrt_devices() {
  unsigned count = 0;
  try {
    count = xrt::system::enumerate_devices();
  } catch (const std::exception& e) {
    const char* setup = std::getenv("XILINX_XRT");
    const std::string what = what_of(e);
    unavailable("no XRT device: " + what +
                (setup || what.find("XILINX_XRT") != std::string::npos
                     ? ""
                     : " (XILINX_XRT is not set: the runtime's setup script was not sourced)"));
  }
  if (count == 0) unavailable("no XRT device: the runtime is set up but finds no card");
  std::vector<std::string> out;
  for (unsigned i = 0; i < count; ++i) {
    xrt::device d = open_device(i);
    out.push_back(d.get_info<xrt::info::device::name>() + " (" + d.get_info<xrt::info::device::bdf>() + ")");
  }
  return out;
}

namespace {

// What one process keeps of the board between calls, so that a call costs its transfers and its run, not a
// device open, an xclbin read and parsed (tens of MB), a kernel context and a pinned allocation per
// buffer. One session at a time, for one (device, xclbin) pair: calls with another pair replace it. Per top,
// the kernel handle (opened once, exclusive: ap_return is read after each run), its xclbin description
// checked once, and one buffer object per argument, grown only when a call needs more than the largest
// before it (a problem's calls are planned at its largest call, so after the first iteration none grows).
struct XrtKernel {
  xrt::kernel kernel;
  xrt::xclbin::kernel description;
  std::vector<xrt::bo> buffers;         // per argument; empty for scalars until first used
  std::vector<std::size_t> capacity;    // bytes each buffer holds
};

// A resident buffer on the board: allocated whole (device-side only unless the host reads ranges of it
// back) in the memory group of the first argument that used it; every later user must be connected to the
// same group.
struct XrtResident {
  xrt::bo bo;
  xrt::memory_group group;
  std::string first_user;  // "kernel.argument", for the message when another user's bank differs
};

struct XrtSession {
  unsigned device_index = 0;
  std::string xclbin_path;
  xrt::device device;
  xrt::xclbin bin;
  xrt::uuid uuid;
  std::map<std::string, XrtKernel> kernels;
  std::map<std::uint64_t, XrtResident> resident;
};

xrt::uuid load_onto(xrt::device& device, const xrt::xclbin& bin, const DeviceOptions& options) {
  try {
    return device.load_xclbin(bin);
  } catch (const std::exception& e) {
    unavailable("loading " + printable(options.xclbin) + " on device " + std::to_string(options.device) + ": " +
                what_of(e));
  }
}

// The session, released at exit before XRT's own static state goes: a handle destroyed after the runtime's
// singletons would call into a torn-down runtime. Static objects and atexit handlers are undone in the
// reverse order of their completion, and the handler is registered after the first session (and so the
// runtime's state) exists.
XrtSession* current_session = nullptr;
void release_session() {
  delete current_session;
  current_session = nullptr;
}

XrtSession& session_for(const DeviceOptions& options, const TopCall& call) {
  XrtSession*& session = current_session;
  if (!session || session->device_index != options.device || session->xclbin_path != options.xclbin) {
    release_session();
    xrt::device device = open_device(options.device);
    xrt::xclbin bin = read_xclbin(options, call);
    // Moved, never default-constructed: xrt::uuid's default constructor calls libuuid, which the device
    // layer does not link.
    xrt::uuid uuid = load_onto(device, bin, options);
    session = new XrtSession{options.device, options.xclbin, std::move(device), std::move(bin), std::move(uuid), {}, {}};
    static const bool registered = (std::atexit(release_session), true);
    (void)registered;
  }
  return *session;
}

XrtKernel& kernel_for(XrtSession& s, const DeviceOptions& options, const TopCall& call) {
  auto it = s.kernels.find(call.top);
  if (it != s.kernels.end()) return it->second;
  XrtKernel k;
  k.description = kernel_in(s.bin, options, call);
  check_arguments(k.description, options, call);
  try {
    k.kernel = xrt::kernel(s.device, s.uuid, call.top, xrt::kernel::cu_access_mode::exclusive);
  } catch (const std::exception& e) {
    unavailable("kernel " + call.top + " on device " + std::to_string(options.device) + ": " + what_of(e));
  }
  k.buffers.resize(call.args.size());
  k.capacity.assign(call.args.size(), 0);
  return s.kernels.emplace(call.top, std::move(k)).first->second;
}

// The whole buffer behind resident argument `a` (argument `index` of `call`, in memory group `group`).
xrt::bo& resident_for(XrtSession& s, const DeviceOptions& options, const TopCall& call, const TopArg& a,
                      xrt::memory_group group) {
  const std::string user = call.top + "." + a.name;
  auto it = s.resident.find(a.resident);
  if (it == s.resident.end()) {
    // Device-side only unless the host reads ranges of it back (a device-only buffer cannot be synced).
    const xrt::bo::flags flags = a.resident_host_copy ? xrt::bo::flags::normal : xrt::bo::flags::device_only;
    XrtResident r{xrt::bo(s.device, a.resident_bytes > 0 ? a.resident_bytes : 1, flags, group), group, user};
    it = s.resident.emplace(a.resident, std::move(r)).first;
  } else if (it->second.group != group) {
    unavailable("argument " + user + " shares the buffer " + it->second.first_user + " writes, but " +
                printable(options.xclbin) + " connects the two to different memory banks (groups " +
                std::to_string(it->second.group) + " and " + std::to_string(group) +
                "): connect both to one bank (docs/deploy.md)");
  }
  return it->second.bo;
}

// The device layer calls tops one after another; the lock keeps that true for callers on several threads
// (the Python module), who share the one session, and orders a resident buffer's release after its use.
std::mutex one_call_at_a_time;

}  // namespace

void release_resident(std::uint64_t id) {
  const std::lock_guard<std::mutex> lock(one_call_at_a_time);
  if (current_session) current_session->resident.erase(id);
}

void run_on_xrt(const DeviceOptions& options, TopCall& call) {
  if (options.xclbin.empty()) unavailable("no --xclbin given (the FPGA binary holding the top, docs/deploy.md)");
  const std::lock_guard<std::mutex> lock(one_call_at_a_time);
  XrtSession& s = session_for(options, call);
  XrtKernel& k = kernel_for(s, options, call);
  // The checks that depend on this call's sizes (each buffer within its bank); the count of arguments and
  // their banks were checked when the kernel was first used.
  check_arguments(k.description, options, call);
  try {
    xrt::run run(k.kernel);
    std::vector<xrt::bo> ranges;  // sub-buffers of resident arguments, alive until the run is done
    ranges.reserve(call.args.size());
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      TopArg& a = call.args[i];
      const int index = static_cast<int>(i);
      if (a.kind == TopArg::Kind::kScalar) {
        if (a.bytes == 4) run.set_arg(index, *static_cast<const std::uint32_t*>(a.data));
        else run.set_arg(index, *static_cast<const std::uint64_t*>(a.data));
        continue;
      }
      if (a.kind == TopArg::Kind::kResident) {
        xrt::bo& whole = resident_for(s, options, call, a, k.kernel.group_id(index));
        // An empty range (no call plans one) would still need a byte of the buffer: its first.
        ranges.emplace_back(whole, a.bytes > 0 ? a.bytes : 1, a.bytes > 0 ? a.offset : 0);
        run.set_arg(index, ranges.back());
        continue;
      }
      // XRT refuses a buffer object of 0 bytes; an empty argument gets the smallest one.
      const std::size_t need = a.bytes > 0 ? a.bytes : 1;
      if (k.capacity[i] < need) {
        k.buffers[i] = xrt::bo(s.device, need, k.kernel.group_id(index));
        k.capacity[i] = need;
      }
      if (a.kind == TopArg::Kind::kIn && a.bytes > 0) {
        k.buffers[i].write(a.data, a.bytes, 0);
        k.buffers[i].sync(XCL_BO_SYNC_BO_TO_DEVICE, a.bytes, 0);
      }
      run.set_arg(index, k.buffers[i]);
    }
    run.start();
    run.wait();
    std::size_t range = 0;
    for (std::size_t i = 0; i < call.args.size(); ++i) {
      TopArg& a = call.args[i];
      if (a.kind == TopArg::Kind::kResident) {
        xrt::bo& r = ranges[range++];
        if (a.read_back && a.bytes > 0) {
          r.sync(XCL_BO_SYNC_BO_FROM_DEVICE, a.bytes, 0);
          r.read(a.data, a.bytes, 0);
        }
        continue;
      }
      if (a.kind != TopArg::Kind::kOut || a.bytes == 0) continue;
      k.buffers[i].sync(XCL_BO_SYNC_BO_FROM_DEVICE, a.bytes, 0);
      k.buffers[i].read(a.data, a.bytes, 0);
    }
    call.status = static_cast<int>(k.kernel.read_register(kApReturnOffset));
  } catch (const UserError&) {
    throw;
  } catch (const std::exception& e) {
    unavailable("kernel " + call.top + " on device " + std::to_string(options.device) + ": " + what_of(e));
  }
}

#endif

}  // namespace lmhls::device
