#pragma once
// Names of the standard face channels shared by lip sync (speech), the face controller (motion) and rig
// profiles: FACS action units are "AU<number>" (e.g. "AU12"), visemes are the 15 below (the common
// MPEG-4 / Oculus set). A rig profile maps each onto a character's own morph targets or joints.
#include <array>
#include <string_view>

namespace dubravka::face {

inline constexpr std::array<std::string_view, 15> kVisemes = {
    "viseme_sil",  // silence, mouth at rest
    "viseme_PP",   // p b m: lips closed
    "viseme_FF",   // f v
    "viseme_TH",   // th
    "viseme_DD",   // t d
    "viseme_kk",   // k g
    "viseme_CH",   // ch j sh
    "viseme_SS",   // s z
    "viseme_nn",   // n l
    "viseme_RR",   // r
    "viseme_aa",   // a
    "viseme_E",    // e
    "viseme_I",    // i
    "viseme_O",    // o
    "viseme_U",    // u
};

}  // namespace dubravka::face
