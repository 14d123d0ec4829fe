# Debian packages: `cpack -G DEB` in the build folder (docs/install.md) makes
#   usvbench      bin/usvbench and share/usvbench (the runtime component)
#   usvbench-mpi  bin/usvbench-mpi (when it is built)
#   usvbench-dev  the library, its headers and the CMake package files
#   python3-usvbench  the Python module in lib/python3/dist-packages (when it is built)
# installed under /usr. The Depends are Debian's packages of the shared
# libraries the executables load (tests/install/deb_test.sh checks every
# NEEDED entry against them) and of the plotting scripts' Python modules.
set(CPACK_PACKAGE_NAME usvbench)
set(CPACK_PACKAGE_VENDOR "usvbench")
set(CPACK_PACKAGE_CONTACT "usvbench maintainers <usvbench@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Trajectory-tracking control of underactuated surface vessels: reproduction, Monte Carlo, tuning")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)

# The packages of the shared libraries: computed with their versions by
# dpkg-shlibdeps (dpkg-dev), which also finds those a build adds (the
# sanitiser runtimes of -DUSVBENCH_SANITIZE=ON); named here without it.
# CPack's DEB generator then also needs the `file` program (package file), which
# a minimal Debian lacks: without it cpack failed on a fresh machine.
find_program(USV_DPKG_SHLIBDEPS dpkg-shlibdeps)
find_program(USV_FILE_PROGRAM file)
if(USV_DPKG_SHLIBDEPS AND USV_FILE_PROGRAM)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(USV_DEB_LIBS "")
  set(USV_DEB_MPI_LIBS "")
else()
  set(USV_DEB_LIBS "libc6, libstdc++6, libgcc-s1, libgomp1, libnlopt0, ")
  set(USV_DEB_MPI_LIBS "libopenmpi3, ")
endif()

set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME usvbench)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "${USV_DEB_LIBS}python3, python3-numpy, python3-matplotlib")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME usvbench-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "usvbench (= ${PROJECT_VERSION}), g++, cmake, libeigen3-dev, nlohmann-json3-dev, libnlopt-dev, libcli11-dev")
if(TARGET usvbench-mpi)
  list(APPEND CPACK_COMPONENTS_ALL mpi)
  set(CPACK_DEBIAN_MPI_PACKAGE_NAME usvbench-mpi)
  set(CPACK_DEBIAN_MPI_PACKAGE_DEPENDS "usvbench (= ${PROJECT_VERSION}), ${USV_DEB_LIBS}${USV_DEB_MPI_LIBS}openmpi-bin")
endif()
if(TARGET _usvbench)
  list(APPEND CPACK_COMPONENTS_ALL python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-usvbench)
  # The module is built for one interpreter version (its file name says cpython-3XY).
  math(EXPR USV_PY_NEXT_MINOR "${Python_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "usvbench (= ${PROJECT_VERSION}), ${USV_DEB_LIBS}python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${USV_PY_NEXT_MINOR}), python3-numpy")
endif()
include(CPack)
