# Speech (issue 5): espeak-ng synthesis, lip sync, audio output, recorded-audio speech and the
# word-timing networks, compiled into dubravka_realizer.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
# pocketsphinx's .pc names /usr/include/sphinxbase, which Debian does not ship: find the parts by hand.
find_path(DUBRAVKA_POCKETSPHINX_INCLUDE pocketsphinx.h PATH_SUFFIXES pocketsphinx REQUIRED)
find_path(DUBRAVKA_SPHINXBASE_INCLUDE sphinxbase/cmd_ln.h PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE} REQUIRED)
find_library(DUBRAVKA_POCKETSPHINX_LIB pocketsphinx REQUIRED)
find_library(DUBRAVKA_SPHINXBASE_LIB sphinxbase REQUIRED)
if(NOT TARGET dubravka_speech_pocketsphinx)
  add_library(dubravka_speech_pocketsphinx INTERFACE IMPORTED)
  target_include_directories(dubravka_speech_pocketsphinx SYSTEM INTERFACE ${DUBRAVKA_POCKETSPHINX_INCLUDE}
                             ${DUBRAVKA_SPHINXBASE_INCLUDE} ${DUBRAVKA_SPHINXBASE_INCLUDE}/sphinxbase)
  target_link_libraries(dubravka_speech_pocketsphinx INTERFACE ${DUBRAVKA_POCKETSPHINX_LIB} ${DUBRAVKA_SPHINXBASE_LIB})
endif()

target_sources(dubravka_realizer PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tts.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tts_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/corpus.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/word_timing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/timing_features.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/timing_phonemes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/timing_network.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/timing_training.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/timing_lengths.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/thesis_networks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/utterance_cache.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/measure_process.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/lipsync.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/audio.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/echo_feed.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recorded.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/speech_engine.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mouth_channels.cpp)
target_include_directories(dubravka_realizer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dubravka_realizer PRIVATE PkgConfig::ESPEAK_NG PkgConfig::PORTAUDIO dubravka_speech_pocketsphinx PkgConfig::SNDFILE spdlog::spdlog pugixml::pugixml)
