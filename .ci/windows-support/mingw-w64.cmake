# The cmake toolchain of the Windows build (.ci/windows): GDAL and PROJ
# (through gdal-src and proj-sys) cross-compiled with MinGW-w64's
# posix-thread compilers, finding libraries only in MinGW's own root,
# never the Linux host's.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(CMAKE_C_COMPILER x86_64-w64-mingw32-gcc-posix)
set(CMAKE_CXX_COMPILER x86_64-w64-mingw32-g++-posix)
set(CMAKE_RC_COMPILER x86_64-w64-mingw32-windres)
set(CMAKE_FIND_ROOT_PATH /usr/x86_64-w64-mingw32)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Sources compiled in batches, one compiler run for many (a unity build,
# which GDAL since 3.9 and PROJ since 9.4 support): the first build takes
# far less time (docs/build.md, "Windows").
set(CMAKE_UNITY_BUILD ON)
# gdal-src names PROJ's static library proj.lib for every Windows target,
# as MSVC names it; MinGW's PROJ build installs libproj.a beside it.
if(DEFINED PROJ_LIBRARY AND PROJ_LIBRARY MATCHES "/proj\\.lib$" AND NOT EXISTS "${PROJ_LIBRARY}")
  string(REGEX REPLACE "/proj\\.lib$" "/libproj.a" runout_mingw_proj "${PROJ_LIBRARY}")
  set(PROJ_LIBRARY "${runout_mingw_proj}" CACHE FILEPATH "PROJ's static library, MinGW's name" FORCE)
endif()
