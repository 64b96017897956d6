// `lmhls device`: what the device layer can run here: the shipped tops (their maxima per call)
// and the XRT devices of this machine. Exit 0 when a device is found, 11 with one line saying what is
// missing when not (the tops are listed either way: --backend csim needs no device).
#include <iostream>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"
#include "host/device/backend.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/rfm_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/y_blocks_top.hpp"
#include "host/device/xrt_runtime.hpp"

namespace lmhls::cli {

CLI::App* add_device_command(CLI::App& app, CommandRunner& run) {
  CLI::App* cmd = app.add_subcommand("device", "List the shipped tops (--backend csim|xrt) and this machine's XRT devices");
  run = [] {
    std::cout << "shipped tops (--backend csim runs them here; --backend xrt on a board, from an xclbin):\n";
    for (const device::RfmTop& t : device::shipped_rfm_tops())
      std::cout << "  " << t.name << "  rfm " << (t.arch == RfmArch::kSeed ? "seed" : "stream") << " "
                << (t.single_precision ? "float" : "double") << ", at most " << t.max_matches << " matches ("
                << t.match_words << " words of 512 bits on its m_axi port)\n";
    auto scalar = [](bool single) { return single ? "float" : "double"; };
    for (const device::JacobianTop& t : device::shipped_jacobian_tops())
      std::cout << "  " << t.name << "  sba linearisation (errors and Jacobian records) " << scalar(t.single_precision)
                << ", at most " << t.max_cameras << " cameras and " << t.max_obs << " observations per call, one every "
                << t.term_ii << " clocks\n";
    for (const device::CameraBlocksTop& t : device::shipped_camera_blocks_tops())
      std::cout << "  " << t.name << "  sba camera blocks (U, W, eps_a) " << scalar(t.single_precision)
                << ", at most " << t.max_cameras << " cameras and " << t.max_obs << " observations per call\n";
    for (const device::PointBlocksTop& t : device::shipped_point_blocks_tops())
      std::cout << "  " << t.name << "  sba point blocks (V, eps_b) " << scalar(t.single_precision) << ", at most "
                << t.max_points << " points and " << t.max_terms << " terms per call\n";
    for (const device::VInverseTop& t : device::shipped_v_inverse_tops())
      std::cout << "  " << t.name << "  sba V*^-1 " << scalar(t.single_precision) << ", at most " << t.max_points
                << " points per call\n";
    for (const device::YBlocksTop& t : device::shipped_y_blocks_tops())
      std::cout << "  " << t.name << "  sba Y blocks " << scalar(t.single_precision) << ", at most " << t.max_obs
                << " observations per call\n";
    for (const device::STileTop& t : device::shipped_s_tile_tops())
      std::cout << "  " << t.name << "  sba S tiles " << scalar(t.single_precision) << ", at most " << t.max_cameras
                << " cameras per call, one term every " << t.term_ii << " clocks\n";
    for (const device::ERhsTop& t : device::shipped_e_rhs_tops())
      std::cout << "  " << t.name << "  sba right-hand side " << scalar(t.single_precision) << ", at most "
                << t.max_cameras << " cameras and " << t.max_obs << " observations per call\n";
    for (const device::BackSubTop& t : device::shipped_back_sub_tops())
      std::cout << "  " << t.name << "  sba back substitution " << scalar(t.single_precision) << ", at most "
                << t.max_points << " points and " << t.max_terms << " terms per call\n";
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
