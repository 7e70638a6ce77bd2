#pragma once
// Shared by the kiosk operations tests (issue 19): temporary folders, small generated media files,
// reading an event log back.
#include <filesystem>
#include <string>
#include <vector>

#include "dubravka/core/message.hpp"

namespace dubravka::test {

inline const std::filesystem::path kTests = DUBRAVKA_TEST_DATA;
inline const std::filesystem::path kSessions = kTests / "recorded_sessions";

// A fresh empty folder under the system temp folder.
std::filesystem::path ops_dir(const std::string& name);
// An MJPG video of `frames` frames at `fps` (grey, or black for frames in [black_from, black_to)).
void write_video(const std::filesystem::path& file, int frames, double fps, int black_from = -1, int black_to = -1);
// A 16 kHz mono 16-bit WAV.
void write_wav16(const std::filesystem::path& file, const std::vector<std::int16_t>& samples);
// The messages of an event log (with every registered type decoded).
std::vector<Message> read_log(const std::filesystem::path& file);
int count_type(const std::vector<Message>& log, const std::string& type);

}  // namespace dubravka::test
