// lmhls._core: the host library (host/) for Python. Every call copies or views its arrays under the GIL,
// then releases the GIL while the pipeline and the kernels run, so several Python threads refine at once.
// A host UserError becomes the lmhls.errors class of its exit code, carrying the CLI's one-line message.
#include <nanobind/nanobind.h>

#include "bindings.hpp"
#include "host/common/errors.hpp"
#include "lmhls/version.hpp"

namespace nb = nanobind;

NB_MODULE(_core, m) {
  m.doc() = "lmhls host library bindings (use the lmhls package, not this module)";
  m.attr("__version__") = LMHLS_VERSION;
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const lmhls::UserError& e) {
      nb::object cls = nb::module_::import_("lmhls.errors").attr("error_class")(static_cast<int>(e.code()));
      PyErr_SetString(cls.ptr(), e.what());
    }
  });
  lmhls::python::bind_refine(m);
  lmhls::python::bind_images(m);
  lmhls::python::bind_ba(m);
}
