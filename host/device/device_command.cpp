// `lmhls device`: what the device layer can run here: the shipped tops (their maxima per call)
// and the XRT devices of this machine. Exit 0 when a device is found, 11 with one line saying what is
// missing when not (the tops are listed either way: --backend csim needs no device). With --xclbin, the
// file is checked first, without a device: which shipped tops it holds, that the arguments sharing a
// buffer kept on the board are connected to one bank (check_shared_banks; exit 11 naming them if not), and
// which arguments of one kernel share a bank (banks_shared_within_kernels: the --part u55c model gives each
// bundle a channel of its own; said, not refused).
#include <algorithm>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"
#include "host/device/backend.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/rfm_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/pcg_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/y_blocks_top.hpp"
#include "host/device/xrt_runtime.hpp"

namespace lmhls::cli {

CLI::App* add_device_command(CLI::App& app, CommandRunner& run) {
  CLI::App* cmd = app.add_subcommand("device", "List the shipped tops (--backend csim|xrt) and this machine's XRT devices");
  auto xclbin = std::make_shared<std::string>();
  cmd->add_option("--xclbin", *xclbin,
                  "also check this xclbin without a device: the shipped tops it holds, and the arguments that share a "
                  "buffer kept on the board connected to one bank");
  run = [xclbin] {
    std::cout << "shipped tops (--backend csim runs them here; --backend xrt on a board, from an xclbin):\n";
    // Whose design each top is of (the list's parts column): the KC705's, the U55C's or both.
    auto parts = [](const char* name) {
      const std::string p = device::shipped_top_parts(name);
      return std::string(p.find(',') == std::string::npos ? "; design: " : "; designs: ") + p;
    };
    for (const device::RfmTop& t : device::shipped_rfm_tops())
      std::cout << "  " << t.name << "  rfm " << (t.arch == RfmArch::kSeed ? "seed" : "stream") << " "
                << (t.single_precision ? "float" : "double") << ", at most " << t.max_matches << " matches ("
                << t.match_words << " words of 512 bits on its m_axi port)" << parts(t.name) << "\n";
    auto scalar = [](bool single) { return single ? "float" : "double"; };
    for (const device::JacobianTop& t : device::shipped_jacobian_tops())
      std::cout << "  " << t.name << "  sba linearisation (errors and Jacobian records) " << scalar(t.single_precision)
                << ", at most " << t.max_cameras << " cameras and " << t.max_obs << " observations per call, one every "
                << t.term_ii << " clocks" << parts(t.name) << "\n";
    for (const device::CameraBlocksTop& t : device::shipped_camera_blocks_tops())
      std::cout << "  " << t.name << "  sba camera blocks (U, W, eps_a) " << scalar(t.single_precision)
                << ", at most " << t.max_cameras << " cameras and " << t.max_obs << " observations per call" << parts(t.name) << "\n";
    for (const device::PointBlocksTop& t : device::shipped_point_blocks_tops())
      std::cout << "  " << t.name << "  sba point blocks (V, eps_b) " << scalar(t.single_precision) << ", at most "
                << t.max_points << " points and " << t.max_terms << " terms per call" << parts(t.name) << "\n";
    for (const device::VInverseTop& t : device::shipped_v_inverse_tops())
      std::cout << "  " << t.name << "  sba V*^-1 " << scalar(t.single_precision) << ", at most " << t.max_points
                << " points per call" << parts(t.name) << "\n";
    for (const device::YBlocksTop& t : device::shipped_y_blocks_tops())
      std::cout << "  " << t.name << "  sba Y blocks " << scalar(t.single_precision) << ", at most " << t.max_obs
                << " observations per call" << parts(t.name) << "\n";
    for (const device::STileTop& t : device::shipped_s_tile_tops())
      std::cout << "  " << t.name << "  sba S tiles " << scalar(t.single_precision) << ", at most " << t.max_cameras
                << " cameras per call, one term every " << t.term_ii << " clocks" << parts(t.name) << "\n";
    for (const device::ERhsTop& t : device::shipped_e_rhs_tops())
      std::cout << "  " << t.name << "  sba right-hand side " << scalar(t.single_precision) << ", at most "
                << t.max_cameras << " cameras and " << t.max_obs << " observations per call" << parts(t.name) << "\n";
    for (const device::PcgTop& t : device::shipped_pcg_tops())
      std::cout << "  " << t.name << "  sba reduced solve (PCG) " << scalar(t.single_precision) << ", at most "
                << t.max_cameras << " cameras and " << t.max_pairs << " S tiles, every CG iteration in one call"
                << parts(t.name) << "\n";
    for (const device::BackSubTop& t : device::shipped_back_sub_tops())
      std::cout << "  " << t.name << "  sba back substitution " << scalar(t.single_precision) << ", at most "
                << t.max_points << " points and " << t.max_terms << " terms per call" << parts(t.name) << "\n";
    if (!xclbin->empty()) {
      device::DeviceOptions o;
      o.backend = device::Backend::kXrt;
      o.xclbin = *xclbin;
      const std::vector<std::string> held = device::xclbin_kernels(o);  // fails with one line when unreadable
      std::cout << "xclbin " << printable(*xclbin) << ":";
      for (const std::string& k : held) std::cout << " " << printable(k, 64);
      std::cout << (held.empty() ? " no kernels\n" : "\n");
      // The pairs of every design (both parts share most tops: each pair is counted once).
      std::set<std::string> counted;
      for (const device::Part part : {device::Part::kKc705, device::Part::kU55c})
        for (const bool single : {true, false}) {
          const std::vector<device::SharedArgument> shared = device::resident_argument_pairs(single, part);
          device::check_shared_banks(o, shared);
          for (const device::SharedArgument& p : shared)
            if (std::count(held.begin(), held.end(), p.writer_top) > 0 && std::count(held.begin(), held.end(), p.reader_top) > 0)
              counted.insert(p.writer_top + "." + p.writer_arg + " " + p.reader_top + "." + p.reader_arg);
        }
      const int pairs = static_cast<int>(counted.size());
      std::cout << "xclbin " << printable(*xclbin) << ": "
                << (pairs > 0 ? "the arguments that share a buffer kept on the board are in one bank each (" +
                                    std::to_string(pairs) + (pairs == 1 ? " pair)\n" : " pairs)\n")
                              : std::string("no two shipped tops that share a buffer kept on the board\n"));
      // What --part u55c assumes: every bundle of a top on a channel of its own.
      const std::vector<device::SharedBank> shared = device::banks_shared_within_kernels(o);
      for (const device::SharedBank& b : shared) {
        std::cout << "xclbin " << printable(*xclbin) << ": " << printable(b.kernel, 64) << " connects";
        for (const std::string& a : b.args) std::cout << " " << printable(a, 32);
        std::cout << " to one bank, " << printable(b.bank, 32)
                  << ": they share its bandwidth, where the --part u55c model gives each a channel of its own\n";
      }
      if (shared.empty() && !held.empty())
        std::cout << "xclbin " << printable(*xclbin)
                  << ": every kernel's arguments are on banks of their own, as the --part u55c model assumes\n";
    }
    if (!device::xrt_available()) {
      std::cout << "xrt: this build has no XRT backend (libxrt-dev was not found when it was configured)\n";
      return static_cast<int>(ExitCode::kDeviceUnavailable);
    }
    const std::vector<std::string> devices = device::xrt_devices();  // fails with one line when none
    for (std::size_t i = 0; i < devices.size(); ++i) std::cout << "xrt device " << i << ": " << devices[i] << "\n";
    return 0;
  };
  return cmd;
}

}  // namespace lmhls::cli
