# The peer libraries whose scan matchers solvers/peers puts behind ScanMatcher (issue 17): PCL,
# MRPT (its slam module) and Open3D, as Debian 12 packages them (scripts/install-deps.sh).
# OMNILRF_WITH_<LIBRARY> = AUTO (use it when found), ON (configure fails when it is missing: the ci
# preset, since install-deps installs them) or OFF. Sets OMNILRF_PEER_<LIBRARY> to whether the
# adapters are built. Looked for here, at the top level, so that the imported targets are visible
# to every target that links omnilrf_solvers.

# omnilrf_peer_option(<VAR> <library name>): the cache option; <VAR>_MODE = REQUIRED, QUIET or OFF.
macro(omnilrf_peer_option var name)
  set(${var} AUTO CACHE STRING
      "Build the ${name} scan-matcher adapters: AUTO (when found), ON (required), OFF")
  set_property(CACHE ${var} PROPERTY STRINGS AUTO ON OFF)
  string(TOUPPER "${${var}}" ${var}_VALUE)
  if(${var}_VALUE STREQUAL "ON")
    set(${var}_MODE REQUIRED)
  elseif(${var}_VALUE STREQUAL "OFF")
    set(${var}_MODE OFF)
  elseif(${var}_VALUE STREQUAL "AUTO")
    set(${var}_MODE QUIET)
  else()
    message(FATAL_ERROR "${var}=${${var}}: must be AUTO, ON or OFF")
  endif()
endmacro()

omnilrf_peer_option(OMNILRF_WITH_PCL "PCL")
omnilrf_peer_option(OMNILRF_WITH_MRPT "MRPT")
omnilrf_peer_option(OMNILRF_WITH_OPEN3D "Open3D")

set(OMNILRF_PEER_PCL OFF)
set(OMNILRF_PEER_MRPT OFF)
set(OMNILRF_PEER_OPEN3D OFF)

if(NOT OMNILRF_WITH_PCL_MODE STREQUAL "OFF")
  set(OMNILRF_PCL_COMPONENTS common search kdtree registration)
  # VTK is optional for these components (through pcl_2d) and not needed; Debian's VTK config
  # also wants MPI for C, a language this project does not enable.
  set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
  find_package(PCL 1.10 ${OMNILRF_WITH_PCL_MODE} COMPONENTS ${OMNILRF_PCL_COMPONENTS})
  unset(CMAKE_DISABLE_FIND_PACKAGE_VTK)
  set(OMNILRF_PEER_PCL ${PCL_FOUND})
endif()

if(NOT OMNILRF_WITH_MRPT_MODE STREQUAL "OFF")
  find_package(mrpt-slam ${OMNILRF_WITH_MRPT_MODE} CONFIG)
  set(OMNILRF_PEER_MRPT ${mrpt-slam_FOUND})
endif()

if(NOT OMNILRF_WITH_OPEN3D_MODE STREQUAL "OFF")
  find_package(Open3D ${OMNILRF_WITH_OPEN3D_MODE} CONFIG)
  find_package(OpenMP ${OMNILRF_WITH_OPEN3D_MODE} COMPONENTS CXX)
  if(Open3D_FOUND AND OpenMP_CXX_FOUND)
    set(OMNILRF_PEER_OPEN3D ON)
  endif()
endif()
