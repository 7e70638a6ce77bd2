#include "ops_support.hpp"

#include <opencv2/videoio.hpp>
#include <sndfile.h>
#include <unistd.h>

#include <stdexcept>

#include "dubravka/core/event_log.hpp"
#include "dubravka/core/message_registry.hpp"

namespace dubravka::test {

std::filesystem::path ops_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dubravka_ops_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write_video(const std::filesystem::path& file, int frames, double fps, int black_from, int black_to) {
  cv::VideoWriter w(file.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(160, 120));
  if (!w.isOpened()) throw std::runtime_error("cannot write " + file.string());
  for (int i = 0; i < frames; ++i) {
    const bool black = i >= black_from && i < black_to;
    w.write(cv::Mat(120, 160, CV_8UC3, black ? cv::Scalar(0, 0, 0) : cv::Scalar(90, 120, 150)));
  }
}

void write_wav16(const std::filesystem::path& file, const std::vector<std::int16_t>& samples) {
  SF_INFO info{};
  info.samplerate = 16000;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(file.c_str(), SFM_WRITE, &info);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  sf_write_short(f, samples.data(), static_cast<sf_count_t>(samples.size()));
  sf_close(f);
}

std::vector<Message> read_log(const std::filesystem::path& file) {
  return read_event_log(file, MessageRegistry::with_core_types());
}

int count_type(const std::vector<Message>& log, const std::string& type) {
  int n = 0;
  for (const auto& m : log) n += m.type == type;
  return n;
}

}  // namespace dubravka::test
