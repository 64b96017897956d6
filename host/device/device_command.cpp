// `lmhls device`: what the device layer can run here: the shipped tops (their maxima and ports' buffers)
// and the XRT devices of this machine. Exit 0 when a device is found, 11 with one line saying what is
// missing when not (the tops are listed either way: --backend csim needs no device).
#include <iostream>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"
#include "host/device/backend.hpp"
#include "host/device/rfm_top.hpp"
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
