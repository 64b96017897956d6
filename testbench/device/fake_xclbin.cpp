#include "testbench/device/fake_xclbin.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lmhls::test {
namespace {

// Little-endian fields appended to a byte string (the layouts of xrt/xclbin.h, which are packed as listed).
struct Bytes {
  std::string s;
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    s.append(b, sizeof v);
  }
  void text(const std::string& t, std::size_t width) {
    std::string f = t.substr(0, width - 1);
    f.resize(width, '\0');
    s += f;
  }
  void zeros(std::size_t n) { s.append(n, '\0'); }
};

std::string mem_topology(const FakeXclbin& x) {
  Bytes b;
  b.put<std::int32_t>(static_cast<std::int32_t>(x.banks.size()));
  b.zeros(4);
  for (const FakeBank& m : x.banks) {
    b.put<std::uint8_t>(1);  // MEM_DDR4
    b.put<std::uint8_t>(1);  // m_used
    b.zeros(6);
    b.put<std::uint64_t>(m.size_kb);
    b.put<std::uint64_t>(0);
    b.text(m.tag, 16);
  }
  return b.s;
}

std::string ip_layout(const FakeXclbin& x) {
  Bytes b;
  b.put<std::int32_t>(static_cast<std::int32_t>(x.kernels.size()));
  b.zeros(4);
  for (std::size_t k = 0; k < x.kernels.size(); ++k) {
    b.put<std::uint32_t>(1);  // IP_KERNEL
    b.put<std::uint32_t>(0);
    b.put<std::uint64_t>(0x1800000 + 0x10000 * k);
    b.text(x.kernels[k].name + ":" + x.kernels[k].name + "_1", 64);
  }
  return b.s;
}

std::string connectivity(const FakeXclbin& x) {
  Bytes b;
  std::int32_t count = 0;
  Bytes body;
  for (std::size_t k = 0; k < x.kernels.size(); ++k)
    for (std::size_t a = 0; a < x.kernels[k].args.size(); ++a) {
      const FakeArg& arg = x.kernels[k].args[a];
      if (!arg.pointer || arg.bank < 0) continue;
      for (int bank = arg.bank; bank <= std::max(arg.bank, arg.last_bank); ++bank) {
        body.put<std::int32_t>(static_cast<std::int32_t>(a));
        body.put<std::int32_t>(static_cast<std::int32_t>(k));
        body.put<std::int32_t>(bank);
        ++count;
      }
    }
  b.put<std::int32_t>(count);
  return b.s + body.s;
}

std::string metadata(const FakeXclbin& x) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<project name=\"fake\">\n"
      "<platform vendor=\"xilinx\" boardid=\"fake\" name=\"fake\" featureRomTime=\"0\">\n"
      "<device name=\"fpga0\" fpgaDevice=\"virtexuplus\" addrWidth=\"0\">\n"
      "<core name=\"OCL_REGION_0\" target=\"hw\" type=\"clc_region\" clockFreq=\"0\" numComputeUnits=\"1\">\n";
  for (std::size_t k = 0; k < x.kernels.size(); ++k) {
    const FakeKernel& kn = x.kernels[k];
    xml += "<kernel name=\"" + kn.name + "\" language=\"c\" vlnv=\"xilinx.com:hls:" + kn.name +
           ":1.0\" preferredWorkGroupSizeMultiple=\"0\" workGroupSize=\"1\" interrupt=\"true\" "
           "hwControlProtocol=\"ap_ctrl_hs\">\n"
           "<port name=\"S_AXI_CONTROL\" mode=\"slave\" range=\"0x1000\" dataWidth=\"32\" portType=\"addressable\" "
           "base=\"0x0\"/>\n";
    for (std::size_t a = 0; a < kn.args.size(); ++a)
      if (kn.args[a].pointer)
        xml += "<port name=\"M_AXI_GMEM" + std::to_string(a) +
               "\" mode=\"master\" range=\"0xFFFFFFFF\" dataWidth=\"512\" portType=\"addressable\" base=\"0x0\"/>\n";
    unsigned offset = 0x10;
    for (std::size_t a = 0; a < kn.args.size(); ++a) {
      const FakeArg& arg = kn.args[a];
      char off[16];
      std::snprintf(off, sizeof off, "0x%x", offset);
      xml += "<arg name=\"" + arg.name + "\" addressQualifier=\"" + (arg.pointer ? "1" : "0") + "\" id=\"" +
             std::to_string(a) + "\" port=\"" + (arg.pointer ? "M_AXI_GMEM" + std::to_string(a) : "S_AXI_CONTROL") +
             "\" size=\"0x8\" offset=\"" + off + "\" type=\"" + (arg.pointer ? "void*" : "int") +
             "\" hostOffset=\"0x0\" hostSize=\"0x8\"/>\n";
      offset += 0xc;
    }
    char base[16];
    std::snprintf(base, sizeof base, "0x%zx", 0x1800000 + 0x10000 * k);
    xml += "<instance name=\"" + kn.name + "_1\"><addrRemap base=\"" + base +
           "\" range=\"0x10000\" port=\"S_AXI_CONTROL\"/></instance>\n</kernel>\n";
  }
  xml += "</core>\n</device>\n</platform>\n</project>\n";
  xml.push_back('\0');
  return xml;
}

}  // namespace

void write_fake_xclbin(const std::string& path, const FakeXclbin& x) {
  struct Section {
    std::uint32_t kind;
    const char* name;
    std::string data;
  };
  const Section sections[] = {{6, "MEM_TOPOLOGY", mem_topology(x)},
                              {8, "IP_LAYOUT", ip_layout(x)},
                              {7, "CONNECTIVITY", connectivity(x)},
                              {2, "EMBEDDED_METADATA", metadata(x)}};
  constexpr std::size_t kAxlf = 496, kSectionHeader = 40;
  const std::size_t n = sizeof sections / sizeof sections[0];
  std::size_t at = (kAxlf - kSectionHeader + kSectionHeader * n + 7) & ~std::size_t{7};
  Bytes headers, body;
  for (const Section& s : sections) {
    body.zeros((8 - (at + body.s.size()) % 8) % 8);
    headers.put<std::uint32_t>(s.kind);
    headers.text(s.name, 16);
    headers.zeros(4);
    headers.put<std::uint64_t>(at + body.s.size());
    headers.put<std::uint64_t>(s.data.size());
    body.s += s.data;
  }
  Bytes head;
  head.s = std::string("xclbin2\0", 8);
  head.put<std::int32_t>(-1);
  head.s.append(28, '\xff');
  head.zeros(256);
  head.put<std::uint64_t>(0);
  // axlf_header: length, timestamps, version 2.1.0, mode, action mask, rom uuid, VBNV, uuid, debug bin.
  head.put<std::uint64_t>(at + body.s.size());
  head.put<std::uint64_t>(0);
  head.put<std::uint64_t>(0);
  head.put<std::uint16_t>(0);
  head.put<std::uint8_t>(2);
  head.put<std::uint8_t>(1);
  head.put<std::uint16_t>(0);
  head.put<std::uint16_t>(0);
  head.zeros(16);
  head.text("xilinx_fake_platform", 64);
  for (int i = 1; i <= 16; ++i) head.put<std::uint8_t>(static_cast<std::uint8_t>(i));
  head.zeros(16);
  head.put<std::uint32_t>(static_cast<std::uint32_t>(n));
  head.zeros(4);
  head.s += headers.s;
  head.s.resize(at, '\0');
  std::ofstream(path, std::ios::binary) << head.s << body.s;
}

}  // namespace lmhls::test
