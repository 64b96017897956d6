// The shipped tops of one kernel, each with its C-simulation entry (the top's extern "C" function) typed
// for its scalar: filled once from the generated table (shipped_tops.hpp) by each kernel's host side.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "host/common/errors.hpp"
#include "host/device/part.hpp"

namespace lmhls::device {

template <class Top, template <class> class Function>
struct TopTable {
  std::vector<Top> tops;
  std::vector<Function<float>> float_fns;    // per top, null for a double top
  std::vector<Function<double>> double_fns;  // per top, null for a float top
  std::vector<unsigned> parts;               // per top, the mask of the parts it belongs to (part_mask)

  void add(Top t, Function<float> f, unsigned part_bits) {
    tops.push_back(t);
    float_fns.push_back(f);
    double_fns.push_back(nullptr);
    parts.push_back(part_bits);
  }
  void add(Top t, Function<double> f, unsigned part_bits) {
    tops.push_back(t);
    float_fns.push_back(nullptr);
    double_fns.push_back(f);
    parts.push_back(part_bits);
  }
  // The entry of the top named `name` for scalar T; null when no such top is of that scalar.
  Function<float> fn(const char* name, float) const { return at(name, float_fns); }
  Function<double> fn(const char* name, double) const { return at(name, double_fns); }

  // The first top of this precision (Top::single_precision) in the design of `part`, or null when the list
  // has none (a step some part's design has no top for: the reduced solve on the KC705).
  const Top* find(bool single_precision, Part part) const {
    for (std::size_t k = 0; k < tops.size(); ++k)
      if (tops[k].single_precision == single_precision && (parts[k] & part_mask(part)) != 0) return &tops[k];
    return nullptr;
  }
  // The same top; fails (ExitCode::kDeviceUnavailable) naming the kind of top ("inverse", "S-tile", ...) when
  // the list has none.
  const Top& for_part(bool single_precision, Part part, const char* kind) const {
    if (const Top* t = find(single_precision, part)) return *t;
    fail(ExitCode::kDeviceUnavailable, std::string("no shipped ") + kind + " top in " +
                                           (single_precision ? "float" : "double") + " for the " +
                                           part_spec(part).name + " (hls/tops/shipped_tops.txt lists the tops)");
  }
  // The entry of the top named `name` for scalar T; fails as above when that top is not of scalar T.
  template <class T>
  Function<T> csim_entry(const char* name, const char* kind) const {
    const Function<T> f = fn(name, T());
    if (!f)
      fail(ExitCode::kDeviceUnavailable, std::string("no shipped ") + kind + " top " + name + " of this precision");
    return f;
  }

 private:
  template <class F>
  F at(const char* name, const std::vector<F>& fns) const {
    for (std::size_t k = 0; k < tops.size(); ++k)
      if (std::string(tops[k].name) == name) return fns[k];
    return nullptr;
  }
};

}  // namespace lmhls::device
