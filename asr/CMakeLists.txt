# asr: two localized microphones, voice activity and endpointing, who spoke (crosstalk rejection and
# collisions), and pocketsphinx recognition against the grammar the dialogue sends for each state.
#
# pocketsphinx and sphinxbase headers clash with OpenCV's (`int64`): they are included only by
# src/recognizer.cpp, src/recognizer_decode.cpp and src/recognizer_lm.cpp, which include no OpenCV header (so no core/media.hpp either).
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist (the headers are under
# the multiarch folder): build the imported target from the folders that do.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
set(_dubravka_ps_includes "")
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND _dubravka_ps_includes "${dir}")
  endif()
endforeach()
add_library(dubravka_pocketsphinx INTERFACE IMPORTED)
target_include_directories(dubravka_pocketsphinx SYSTEM INTERFACE ${_dubravka_ps_includes})
target_link_directories(dubravka_pocketsphinx INTERFACE ${POCKETSPHINX_LIBRARY_DIRS})
target_link_libraries(dubravka_pocketsphinx INTERFACE ${POCKETSPHINX_LIBRARIES})
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

dubravka_module(dubravka_asr
  SOURCES
    src/audio.cpp
    src/audio_source.cpp
    src/capture.cpp
    src/endpointer.cpp
    src/hesitation_fillers.cpp
    src/jsgf.cpp
    src/jsgf_lexer.cpp
    src/jsgf_parser.cpp
    src/language_model.cpp
    src/listener.cpp
    src/pipeline.cpp
    src/pipeline_worker.cpp
    src/portaudio_source.cpp
    src/pass_scoring.cpp
    src/pronunciation.cpp
    src/recognizer.cpp
    src/recognizer_decode.cpp
    src/recognizer_lm.cpp
    src/recognizer_options.cpp
    src/recognizer_support.cpp
    src/session_source.cpp
    src/speech_likeness.cpp
  PUBLIC_DEPS dubravka_core
  PRIVATE_DEPS spdlog::spdlog PkgConfig::SNDFILE dubravka_pocketsphinx PkgConfig::PORTAUDIO
               PkgConfig::SAMPLERATE PkgConfig::ESPEAK_NG)
target_compile_definitions(dubravka_asr PRIVATE
  DUBRAVKA_ASR_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DUBRAVKA_POCKETSPHINX_MODEL_DIR="/usr/share/pocketsphinx/model/en-us")
