# The MCAP writer (docs/recording.md): our own, zstd and lz4 from Debian.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
onestack_add_library(mcap SOURCES src/writer.cpp src/reader.cpp PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()
