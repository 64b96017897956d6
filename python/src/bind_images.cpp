// lmhls.refine_images: the image path of `lmhls refine IMG1 IMG2` on paths or numpy images; and for
// lmhls.batch, the pair-list reader and the option check of `lmhls refine --pairs`.
//
// Options are the CLI's own: keyword arguments become `--name=value` tokens parsed by a CLI11 app on which
// host/image/image_command.cpp registers its options (add_image_options) next to the core's
// (host/rfm/refine_settings.hpp), and resolve_pair_options turns them into PairOptions exactly as
// `lmhls refine` does. An option added to the CLI's image path is therefore a keyword here with the same
// default, check and message.
#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <variant>

#include "arrays.hpp"
#include "bindings.hpp"
#include "host/common/errors.hpp"
#include "host/image/batch.hpp"
#include "host/image/image_command.hpp"
#include "host/image/pair_pipeline.hpp"
#include "host/rfm/refine_settings.hpp"

namespace lmhls::python {
namespace {

struct ParsedOptions {
  image::PairOptions pair;
  image::OutputOptions outputs;
};

// Keyword arguments -> CLI tokens. Flags take a bool; other options any value whose str() the CLI parses.
std::vector<std::string> option_tokens(CLI::App& app, const nb::dict& options) {
  std::vector<std::string> tokens;
  for (auto [key, value] : options) {
    const std::string name = nb::cast<std::string>(nb::str(key));
    std::string flag = "--" + name;
    std::replace(flag.begin(), flag.end(), '_', '-');
    const CLI::Option* opt = app.get_option_no_throw(flag);
    if (opt == nullptr || opt->get_positional() || flag == "--help")
      throw nb::type_error(("refine_images() got an unexpected keyword argument '" + name + "'").c_str());
    if (value.is_none()) continue;
    const bool is_bool = nb::isinstance<nb::bool_>(value);
    if (opt->get_items_expected_max() == 0) {
      if (!is_bool) throw nb::type_error(("refine_images(): " + name + " is a flag and takes True or False").c_str());
      if (nb::cast<bool>(value)) tokens.push_back(flag);
      continue;
    }
    if (is_bool) throw nb::type_error(("refine_images(): " + name + " takes a value, not True/False").c_str());
    tokens.push_back(flag + "=" + nb::cast<std::string>(nb::str(value)));
  }
  return tokens;
}

ParsedOptions parse_options(const nb::dict& options) {
  CLI::App app{"refine_images"};
  image::ImageCliOptions io;
  RefineSettings core;
  std::string out;
  image::add_image_options(&app, io);
  add_refine_options(app, core);
  app.add_option("--out", out);
  std::vector<std::string> tokens = option_tokens(app, options);
  for (const char* batch : {"--pairs", "--jobs"})
    if (app.get_option_no_throw(batch) != nullptr)
      for (const auto& t : tokens)
        if (t.rfind(std::string(batch) + "=", 0) == 0)
          fail(ExitCode::kUsage, std::string(batch + 2) + ": a batch option of the CLI; use lmhls.batch for many pairs");
  std::reverse(tokens.begin(), tokens.end());  // CLI11 consumes the vector from the back
  try {
    app.parse(tokens);
  } catch (const CLI::ParseError& e) {
    fail(ExitCode::kUsage, e.what());
  }
  ParsedOptions parsed;
  parsed.pair = image::resolve_pair_options(io, to_options(core));
  parsed.outputs = image::OutputOptions{out, io.matches_out, io.draw, io.draw_lines};
  return parsed;
}

// A uint8 image array (H, W), (H, W, 1), (H, W, 3) BGR or (H, W, 4) BGRA as a CV_8UC1 matrix: a view of the
// caller's memory when rows are evenly strided and pixels contiguous (the usual numpy / cv2 layout), else a
// copy; colour is converted with cv::cvtColor as OpenCV's own loaders do.
cv::Mat gray_of(const AnyArray& a, const std::string& name) {
  const bool u8 = a.dtype() == nb::dtype<std::uint8_t>();
  const std::size_t channels = a.ndim() == 3 ? a.shape(2) : 1;
  if (!u8 || (a.ndim() != 2 && a.ndim() != 3) || (a.ndim() == 3 && channels != 1 && channels != 3 && channels != 4))
    array_error(name + ": expected a uint8 image array of shape (H, W) grayscale or (H, W, 3) BGR, got " + describe(a));
  const int rows = int(a.shape(0)), cols = int(a.shape(1)), type = CV_8UC(int(channels));
  const bool packed = (a.ndim() == 2 || a.stride(2) == 1) && a.stride(1) == std::int64_t(channels) &&
                      a.stride(0) >= std::int64_t(channels) * cols;
  cv::Mat m;
  if (packed) {
    m = cv::Mat(rows, cols, type, const_cast<void*>(a.data()), std::size_t(a.stride(0)));
  } else {
    m.create(rows, cols, type);
    const auto* base = static_cast<const std::uint8_t*>(a.data());
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x)
        for (std::size_t c = 0; c < channels; ++c)
          m.ptr<std::uint8_t>(y)[x * channels + c] =
              base[y * a.stride(0) + x * a.stride(1) + (a.ndim() == 3 ? std::int64_t(c) * a.stride(2) : 0)];
  }
  if (channels == 1) return m;
  cv::Mat gray;
  cv::cvtColor(m, gray, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  return gray;
}

using ImageArg = std::variant<std::string, AnyArray>;

// The pairs of the list at `path` as (line, image1, image2, parse_error) tuples. Paths are bytes both ways, as the file holds
// them (a path need not be UTF-8); the messages are printable text.
nb::list read_pair_list(const nb::bytes& path) {
  std::vector<image::PairListItem> items;
  {
    const std::string list(path.c_str(), path.size());
    nb::gil_scoped_release release;
    items = image::read_pair_list(list);
  }
  nb::list out;
  for (const image::PairListItem& item : items)
    out.append(nb::make_tuple(item.line, nb::bytes(item.image1.data(), item.image1.size()),
                              nb::bytes(item.image2.data(), item.image2.size()), item.parse_error));
  return out;
}

nb::dict refine_images(const ImageArg& img1, const ImageArg& img2, const nb::dict& options) {
  const ParsedOptions parsed = parse_options(options);
  image::check_outputs(parsed.outputs);
  const bool paths = std::holds_alternative<std::string>(img1) && std::holds_alternative<std::string>(img2);
  image::PairResult r;
  if (paths) {
    const std::string p1 = std::get<std::string>(img1), p2 = std::get<std::string>(img2);
    nb::gil_scoped_release release;
    r = image::run_pair(p1, p2, parsed.pair);
  } else {
    // Arrays are converted (or viewed) under the GIL; files are loaded as the CLI loads them.
    cv::Mat g1, g2;
    std::string n1 = "img1", n2 = "img2";
    if (std::holds_alternative<AnyArray>(img1)) g1 = gray_of(std::get<AnyArray>(img1), "img1"), n1 = "img1 (array)";
    else n1 = std::get<std::string>(img1);
    if (std::holds_alternative<AnyArray>(img2)) g2 = gray_of(std::get<AnyArray>(img2), "img2"), n2 = "img2 (array)";
    else n2 = std::get<std::string>(img2);
    nb::gil_scoped_release release;
    image::LoadedImage l1 = g1.empty() ? image::load_grayscale(n1, parsed.pair.max_size)
                                       : image::prepare_grayscale(g1, parsed.pair.max_size, n1);
    image::LoadedImage l2 = g2.empty() ? image::load_grayscale(n2, parsed.pair.max_size)
                                       : image::prepare_grayscale(g2, parsed.pair.max_size, n2);
    r = image::run_pair(std::move(l1), std::move(l2), n1, n2, parsed.pair);
  }
  {
    nb::gil_scoped_release release;
    image::write_outputs(r, parsed.outputs);
  }
  nb::dict d;
  d["json"] = image::pair_json(r).dump();
  std::vector<double> F(9), F0(9);
  for (int k = 0; k < 9; ++k) F[k] = r.estimate.F(k / 3, k % 3), F0[k] = r.estimate.F_initial(k / 3, k % 3);
  d["F"] = to_numpy(std::move(F), {3, 3});
  d["F_initial"] = to_numpy(std::move(F0), {3, 3});
  const std::size_t n = r.matches.size();
  std::vector<double> matches(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    matches[4 * i] = r.matches[i].x1, matches[4 * i + 1] = r.matches[i].y1;
    matches[4 * i + 2] = r.matches[i].x2, matches[4 * i + 3] = r.matches[i].y2;
  }
  std::vector<std::uint8_t> inlier(r.estimate.inlier.begin(), r.estimate.inlier.end());
  d["matches"] = to_numpy(std::move(matches), {n, 4});
  d["inlier"] = to_numpy(std::move(inlier), {n});
  return d;
}

}  // namespace

void bind_images(nb::module_& m) {
  m.def("refine_images", &refine_images, nb::arg("img1"), nb::arg("img2"), nb::arg("options"),
        "Image-pair pipeline of `lmhls refine IMG1 IMG2`; options as a dict of CLI option names "
        "(underscores for dashes). Use lmhls.refine_images, which documents them.");
  m.def(
      "check_image_options", [](const nb::dict& options) { parse_options(options); }, nb::arg("options"),
      "Checks refine_images options as refine_images does before it opens an image (UsageError, TypeError).");
  m.def("read_pair_list", &read_pair_list, nb::arg("path"),
        "The pairs of a `lmhls refine --pairs` list: (line, image1, image2, parse_error) tuples, paths as bytes.");
  m.def(
      "image_option_help",
      []() {
        CLI::App app{"refine_images"};
        image::ImageCliOptions io;
        image::add_image_options(&app, io);
        return app.help();
      },
      "The CLI's help text of the image options.");
  m.def(
      "set_opencv_threads", [](int n) { cv::setNumThreads(n); }, nb::arg("n"),
      "Threads OpenCV uses inside one call (SIFT); the batch sets 1 per worker thread, as `lmhls refine --pairs`.");
}

}  // namespace lmhls::python
