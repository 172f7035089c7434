# Finds every third-party dependency. Each comes from a Debian 12 package; a missing one stops
# configure with the name of the package to install (scripts/install-deps.sh installs them all).

macro(nrg_require_package name debian)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "nrg: ${name} not found. Install the Debian package '${debian}' "
                        "(or run: sudo scripts/install-deps.sh)")
  endif()
endmacro()

nrg_require_package(Eigen3 libeigen3-dev 3.4 NO_MODULE)
nrg_require_package(Spectra libspectra-dev HINTS /usr/share/spectra/cmake)
nrg_require_package(nanoflann libnanoflann-dev HINTS /usr/share/nanoflann/cmake)
nrg_require_package(CLI11 libcli11-dev)
nrg_require_package(nlohmann_json nlohmann-json3-dev)
nrg_require_package(TBB libtbb-dev)

# CGAL 5.5 is header-only. Keep its headers inside the few .cpp files that need them.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
set(CGAL_DATA_DIR ".")
nrg_require_package(CGAL libcgal-dev)

find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "nrg: pkg-config not found. Install the Debian package 'pkg-config'")
endif()
pkg_check_modules(NRG_CLP QUIET IMPORTED_TARGET clp)
if(NOT NRG_CLP_FOUND)
  message(FATAL_ERROR "nrg: COIN-OR Clp not found. Install the Debian package 'coinor-libclp-dev'")
endif()
pkg_check_modules(NRG_CBC QUIET IMPORTED_TARGET cbc)
if(NOT NRG_CBC_FOUND)
  message(FATAL_ERROR "nrg: COIN-OR Cbc not found. Install the Debian package 'coinor-libcbc-dev'")
endif()

if(NRG_BUILD_TESTS)
  nrg_require_package(GTest libgtest-dev)
endif()
if(NRG_BUILD_BENCH)
  nrg_require_package(benchmark libbenchmark-dev)
endif()

# OpenMPI (Debian libopenmpi-dev, openmpi-bin) for `mpirun nrg batch`: on by default when found.
# Only MPI's C API is used (from C++), so skip the deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI QUIET COMPONENTS CXX)
option(NRG_WITH_MPI "Build nrg batch with MPI (libopenmpi-dev)" ${MPI_CXX_FOUND})
if(NRG_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "nrg: NRG_WITH_MPI is on but MPI was not found. Install the Debian packages "
                      "'libopenmpi-dev' and 'openmpi-bin' (or configure with -DNRG_WITH_MPI=OFF)")
endif()
