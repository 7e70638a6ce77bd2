# Third-party dependencies, all from Debian packages listed in tools/deps.txt.
# Imported targets put their include folders on -isystem, so their warnings do not trip -Werror.

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

if(DUBRAVKA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(DUBRAVKA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# OpenCV's config exports plain library names with include folders set globally; wrap them in one
# imported target so its headers are system headers too.
add_library(dubravka_opencv INTERFACE IMPORTED)
target_link_libraries(dubravka_opencv INTERFACE ${OpenCV_LIBS})
target_include_directories(dubravka_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})

# Snowball stemmers (libstemmer-dev) for the dialogue's robust matching; Debian ships no CMake or
# pkg-config file for it.
find_path(STEMMER_INCLUDE_DIR libstemmer.h REQUIRED)
find_library(STEMMER_LIBRARY stemmer REQUIRED)
add_library(dubravka_stemmer INTERFACE IMPORTED)
target_link_libraries(dubravka_stemmer INTERFACE ${STEMMER_LIBRARY})
target_include_directories(dubravka_stemmer SYSTEM INTERFACE ${STEMMER_INCLUDE_DIR})
