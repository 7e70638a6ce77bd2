#include "dubravka/kiosk/script_watch.hpp"

#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "dubravka/core/diagnostic.hpp"
#include "dubravka/kiosk/health.hpp"

namespace dubravka::kiosk {
namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

ScriptWatcher::ScriptWatcher(Kiosk& kiosk, Bus& bus, Clock& clock, std::filesystem::path script, Duration period)
    : kiosk_(kiosk), bus_(bus), clock_(clock), script_(std::move(script)), period_(period) {
  std::error_code ec;
  mtime_ = std::filesystem::last_write_time(script_, ec);
  text_ = read_all(script_);
  next_look_ = clock_.now() + period_;
  kiosk_.on_script_swapped([this](const std::filesystem::path& file) {
    ++swapped_;
    spdlog::info("kiosk: script {} has taken over", file.string());
  });
}

void ScriptWatcher::poll() {
  if (clock_.now() < next_look_) return;
  next_look_ = clock_.now() + period_;
  std::error_code ec;
  const auto mtime = std::filesystem::last_write_time(script_, ec);
  if (ec || mtime == mtime_) return;  // gone for a moment (an editor replacing it) or unchanged
  mtime_ = mtime;
  std::string text = read_all(script_);
  if (text == text_) return;  // touched, not changed
  text_ = std::move(text);
  try {
    kiosk_.stage_script(script_);
  } catch (const InputError& e) {
    ++refused_;
    std::string detail = script_.string() + " refused (" + std::to_string(e.diagnostics().size()) + " problem(s)); the running script stays:";
    for (const auto& d : e.diagnostics()) {
      spdlog::error("kiosk: script: {}", d.to_string());
      detail += "\n" + d.to_string();
    }
    report_fault(bus_, clock_, "script", true, detail);
    faulted_ = true;
    return;
  }
  ++staged_;
  spdlog::info("kiosk: script {} changed and is usable: it takes over at the next idle moment", script_.string());
  if (faulted_) report_fault(bus_, clock_, "script", false, script_.string() + " is usable again");
  faulted_ = false;
}

}  // namespace dubravka::kiosk
