# The solver stack as static archives, for the program whose start-up time counts (`cairn`, the
# graph tools; services/CMakeLists.txt): linked against the shared libraries, most of a short
# `cairn` run is the dynamic loader relocating and page-faulting in 25 libraries (three copies of
# OpenBLAS' symbols among them: libopenblas, and libblas/liblapack through Debian's
# alternatives). What it gains: docs/process_tuning.md. Debian ships position-independent
# archives of Ceres, glog, gflags, CHOLMOD and its orderings, CXSparse, OpenBLAS (with its LAPACK)
# and gfortran, which a PIE executable can take in; what stays shared: libgomp, METIS (no archive
# in Debian), the libunwind that glog's archive calls (its archive is not position-independent),
# libgcc_s, libc (services/CMakeLists.txt links libstdc++ statically into `cairn` as well).
#
# CAIRN_STATIC_SOLVER_STACK (cache): AUTO (default) uses the archives when every one is there and a
# test program links with them, ON insists on them, OFF links the shared libraries as the library
# targets do. Sets CAIRN_STATIC_SOLVER_STACK_ENABLED and CAIRN_STATIC_SOLVER_STACK_LIBRARIES (in
# link order). The library targets and the exported package never see the archives.
set(CAIRN_STATIC_SOLVER_STACK AUTO CACHE STRING
    "Link Ceres, CHOLMOD, OpenBLAS and the rest into the cairn program (faster start): AUTO, ON, OFF")
set_property(CACHE CAIRN_STATIC_SOLVER_STACK PROPERTY STRINGS AUTO ON OFF)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # CHOLMOD's archive calls libgomp (kept shared)

set(_cairn_static_archives ceres glog gflags cholmod ccolamd camd colamd amd suitesparseconfig
    cxsparse openblas)
set(_cairn_static_libraries "")
set(_cairn_static_missing "")
foreach(name IN LISTS _cairn_static_archives)
  find_library(CAIRN_STATIC_${name}_ARCHIVE NAMES lib${name}.a)
  if(CAIRN_STATIC_${name}_ARCHIVE)
    list(APPEND _cairn_static_libraries ${CAIRN_STATIC_${name}_ARCHIVE})
  else()
    list(APPEND _cairn_static_missing lib${name}.a)
  endif()
endforeach()
# OpenBLAS' LAPACK is Fortran: gfortran's run-time library (libgfortran-12-dev) and libquadmath.
foreach(name gfortran quadmath)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a
                  OUTPUT_VARIABLE _cairn_archive OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(IS_ABSOLUTE "${_cairn_archive}" AND EXISTS "${_cairn_archive}")
    list(APPEND _cairn_static_libraries ${_cairn_archive})
  else()
    list(APPEND _cairn_static_missing lib${name}.a)
  endif()
endforeach()
find_library(CAIRN_METIS_LIBRARY NAMES metis libmetis.so.5)     # CHOLMOD's nested dissection
find_library(CAIRN_UNWIND_LIBRARY NAMES libunwind.so unwind)   # glog's stack traces
foreach(var CAIRN_METIS_LIBRARY CAIRN_UNWIND_LIBRARY)
  if(${var})
    # libunwind also exports the C++ unwinder's _Unwind_* functions: libgcc_s goes ahead of it, so
    # that exceptions keep unwinding through GCC's unwinder (as with the shared glog, which loads
    # libunwind after libgcc_s).
    if(var STREQUAL "CAIRN_UNWIND_LIBRARY")
      list(APPEND _cairn_static_libraries gcc_s)
    endif()
    list(APPEND _cairn_static_libraries ${${var}})
  else()
    list(APPEND _cairn_static_missing ${var})
  endif()
endforeach()
list(APPEND _cairn_static_libraries OpenMP::OpenMP_CXX Threads::Threads ${CMAKE_DL_LIBS} m)

# Whether a program calling Ceres' sparse Cholesky and OpenBLAS links with the archives alone
# (probed again when the list changes).
set(CAIRN_STATIC_SOLVER_STACK_ENABLED OFF)
if(NOT CAIRN_STATIC_SOLVER_STACK STREQUAL "OFF" AND NOT _cairn_static_missing)
  if(NOT "${_cairn_static_libraries}" STREQUAL "${CAIRN_STATIC_SOLVER_STACK_PROBED}")
    unset(CAIRN_STATIC_SOLVER_STACK_LINKS CACHE)
    get_target_property(_cairn_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
    set(_cairn_probe ${CMAKE_BINARY_DIR}/CMakeFiles/cairn_static_solver_stack.cpp)
    file(WRITE ${_cairn_probe} "#include <ceres/ceres.h>\n"
         "extern \"C\" void openblas_set_num_threads(int);\n"
         "int main() { openblas_set_num_threads(1); ceres::Problem p; ceres::Solver::Options o;\n"
         "  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY; ceres::Solver::Summary s;\n"
         "  ceres::Solve(o, &p, &s); return 0; }\n")
    message(STATUS "Checking that the solver stack links statically")
    try_compile(CAIRN_STATIC_SOLVER_STACK_LINKS ${CMAKE_BINARY_DIR}/CMakeFiles/cairn_static_probe
                ${_cairn_probe}
                CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${_cairn_eigen_include}"
                CXX_STANDARD 17
                LINK_OPTIONS -Wl,--as-needed
                LINK_LIBRARIES ${_cairn_static_libraries}
                OUTPUT_VARIABLE _cairn_probe_output)
    file(WRITE ${CMAKE_BINARY_DIR}/CMakeFiles/cairn_static_solver_stack.log "${_cairn_probe_output}")
    set(CAIRN_STATIC_SOLVER_STACK_PROBED "${_cairn_static_libraries}" CACHE INTERNAL "")
  endif()
  if(CAIRN_STATIC_SOLVER_STACK_LINKS)
    set(CAIRN_STATIC_SOLVER_STACK_ENABLED ON)
  endif()
endif()

if(CAIRN_STATIC_SOLVER_STACK_ENABLED)
  message(STATUS "cairn links the solver stack statically")
elseif(NOT CAIRN_STATIC_SOLVER_STACK STREQUAL "OFF")
  if(_cairn_static_missing)
    set(_cairn_why "missing: ${_cairn_static_missing}")
  else()
    set(_cairn_why "the test link failed, see CMakeFiles/cairn_static_solver_stack.log")
  endif()
  if(CAIRN_STATIC_SOLVER_STACK STREQUAL "ON")
    message(FATAL_ERROR "CAIRN_STATIC_SOLVER_STACK=ON, but the static solver stack is not usable "
                        "(${_cairn_why})")
  endif()
  message(STATUS "cairn links the shared solver libraries (${_cairn_why})")
endif()
set(CAIRN_STATIC_SOLVER_STACK_LIBRARIES ${_cairn_static_libraries})
