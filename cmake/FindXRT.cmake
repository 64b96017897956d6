# Finds the Xilinx Runtime's native C++ API (Debian's libxrt-dev, or an XRT installation under
# $XILINX_XRT) and defines XRT::XRT. XRT's own xrt.pc is not used: Debian's 2.13 package writes its
# prefix twice (-I/usr/usr/include), so the headers and libraries are looked up directly:
#   <xrt/xrt_device.h> below the include folder .../include/xrt (Debian) or .../include ($XILINX_XRT);
#   xrt_coreutil (the native API) and xrt_core (the shim loader the device opens through).
#   XRT_FOUND, XRT_INCLUDE_DIR, XRT_COREUTIL_LIBRARY, XRT_CORE_LIBRARY
find_path(XRT_INCLUDE_DIR xrt/xrt_device.h HINTS $ENV{XILINX_XRT}/include PATH_SUFFIXES xrt)
find_library(XRT_COREUTIL_LIBRARY xrt_coreutil HINTS $ENV{XILINX_XRT}/lib)
find_library(XRT_CORE_LIBRARY xrt_core HINTS $ENV{XILINX_XRT}/lib)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(XRT REQUIRED_VARS XRT_COREUTIL_LIBRARY XRT_CORE_LIBRARY XRT_INCLUDE_DIR)
if(XRT_FOUND AND NOT TARGET XRT::XRT)
  add_library(XRT::coreutil UNKNOWN IMPORTED)
  set_target_properties(XRT::coreutil PROPERTIES IMPORTED_LOCATION "${XRT_COREUTIL_LIBRARY}"
                                                 INTERFACE_INCLUDE_DIRECTORIES "${XRT_INCLUDE_DIR}")
  add_library(XRT::core UNKNOWN IMPORTED)
  set_target_properties(XRT::core PROPERTIES IMPORTED_LOCATION "${XRT_CORE_LIBRARY}")
  add_library(XRT::XRT INTERFACE IMPORTED)
  set_target_properties(XRT::XRT PROPERTIES INTERFACE_LINK_LIBRARIES "XRT::coreutil;XRT::core")
endif()
mark_as_advanced(XRT_INCLUDE_DIR XRT_COREUTIL_LIBRARY XRT_CORE_LIBRARY)
