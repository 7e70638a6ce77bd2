// The timeline page: inline SVG with CSS colours per kind, <title> hover texts, and a small script that
// fits each label into its bar (measured in the browser) and reports on the page that it ran.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "dubravka/core/xml_text.hpp"
#include "timeline_model.hpp"

namespace dubravka::kiosk {
namespace {

constexpr double kLabelWidth = 210;  // the lane names' column
constexpr double kTop = 34;          // the time axis above the lanes
constexpr double kLaneHeight = 22, kGroupGap = 8, kBarInset = 3;

// Colours: users' presence green/amber/grey, voice purple, lines by addressee (left blue, right
// orange, both teal), verdicts strong green and red. Dark bars get white text.
constexpr const char* kStyle = R"(
body{font:13px/1.35 sans-serif;margin:8px;color:#222;background:#fff}
h1{font-size:18px;margin:0 0 2px} p.summary,p.legend{margin:0 0 6px}
.key{display:inline-block;width:12px;height:12px;margin:0 3px 0 8px;vertical-align:-1px}
svg text{font:12px sans-serif;dominant-baseline:central} svg .name{fill:#222}
.band-0{fill:#f6f6f6} .band-1{fill:#ffffff} .group-line{stroke:#999;stroke-width:1}
.tick{stroke:#ccc;stroke-width:1} .tick-label{fill:#555;font-size:11px;text-anchor:middle}
.span rect{stroke:none} .span:hover rect{stroke:#000;stroke-width:1.5} .span text{fill:#111;pointer-events:none}
.present-agent rect{fill:#7cc47c} .present-other rect{fill:#f2c14e} .present-away rect{fill:#b5b5b5} .present-unknown rect{fill:#a9cbe8}
.voice rect{fill:#9467bd} .words rect{fill:#d8c7ea} .unheard rect{fill:#f4a6ad}
.state-a rect{fill:#c9ca4a} .state-b rect{fill:#e6e6a3}
.to-left rect{fill:#1f77b4} .to-right rect{fill:#ff7f0e} .to-both rect{fill:#17a2b8} .to-none rect{fill:#555}
.to-left text,.to-both text,.to-none text,.voice text,.met text,.unmet text,.behaviour text,.walk text{fill:#fff}
.gaze-left rect{fill:#aac9ec} .gaze-right rect{fill:#ffc48a} .gaze-other rect,.gaze-none rect{fill:#dedede}
.behaviour rect{fill:#8c564b} .face rect{fill:#e377c2} .walk rect{fill:#5f5f5f}
.met rect{fill:#1a9641} .unmet rect{fill:#d7191c}
.collision{stroke:#000;stroke-width:2}
.key.present-agent{background:#7cc47c} .key.present-other{background:#f2c14e} .key.present-away{background:#b5b5b5}
.key.present-unknown{background:#a9cbe8} .key.voice{background:#9467bd} .key.words{background:#d8c7ea} .key.unheard{background:#f4a6ad}
.key.to-left{background:#1f77b4} .key.to-right{background:#ff7f0e} .key.to-both{background:#17a2b8}
.key.met{background:#1a9641} .key.unmet{background:#d7191c}
)";

// Fits labels (the page's own check that text fits) and leaves markers a test reads from the DOM:
// data-timeline="ready", data-labels, data-overflow, and the drawing's position in the page.
constexpr const char* kScript = R"(
(function(){
  var root=document.documentElement, texts=document.querySelectorAll('svg text[data-w]'), overflow=0;
  for (var i=0;i<texts.length;i++){
    var t=texts[i], w=+t.getAttribute('data-w'), s=t.textContent;
    if (w<10){ t.textContent=''; continue; }
    while (s.length>1 && t.getComputedTextLength()>w){ s=s.slice(0,Math.max(1,s.length-2)); t.textContent=s+'…'; }
    if (t.getComputedTextLength()>w+0.5) overflow++;
  }
  var box=document.getElementById('timeline').getBoundingClientRect();
  root.setAttribute('data-labels',texts.length); root.setAttribute('data-overflow',overflow);
  root.setAttribute('data-svg-left',Math.round(box.left+window.scrollX)); root.setAttribute('data-svg-top',Math.round(box.top+window.scrollY));
  root.setAttribute('data-timeline','ready');
})();
)";

const std::pair<const char*, const char*> kLegend[] = {
    {"present-agent", "attending to her"}, {"present-other", "to the other visitor"}, {"present-away", "away"},
    {"present-unknown", "present, face not seen"}, {"voice", "voice"}, {"words", "recognized"}, {"unheard", "not understood"},
    {"to-left", "to left"}, {"to-right", "to right"}, {"to-both", "to both"}, {"met", "met"}, {"unmet", "not met"}};

std::string num(double v) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << v;
  return out.str();
}

// A label no wider than `w` pixels at about 5 px a character (the page's script fits it exactly).
std::string rough_fit(const std::string& s, double w) {
  const auto n = static_cast<std::size_t>(std::max(0.0, w / 5.0));
  if (s.size() <= n) return s;
  std::size_t cut = n;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 character
  return s.substr(0, cut);
}

double tick_step(double pps) {
  for (double step : {0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 30.0, 60.0, 120.0, 300.0})
    if (step * pps >= 60) return step;
  return 600;
}

}  // namespace

std::string timeline_html(const std::vector<TimelineLane>& lanes, const TimelinePage& page, double duration) {
  // At least 20 px a second (long sessions scroll sideways), wider for short ones.
  const double pps = std::max(20.0, 1300.0 / duration);
  const double x0 = kLabelWidth, width = x0 + duration * pps + 24;
  auto x = [&](double t) { return x0 + std::clamp(t, 0.0, duration) * pps; };
  std::vector<double> ys;
  double y = kTop;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    if (i > 0 && lanes[i].group != lanes[i - 1].group) y += kGroupGap;
    ys.push_back(y);
    y += kLaneHeight;
  }
  const double height = y + 10;
  int met = 0;
  for (const auto& r : page.results) met += r.met ? 1 : 0;

  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\" data-timeline=\"loading\"><head><meta charset=\"utf-8\">"
      << "<title>Dubravka timeline: " << xml_escape(page.title) << "</title>\n"
      << "<script>window.addEventListener('error',function(e){var r=document.documentElement;"
         "r.setAttribute('data-errors',(r.getAttribute('data-errors')||'')+e.message+';');});</script>\n"
      << "<style>" << kStyle << "</style></head>\n<body>\n<h1>" << xml_escape(page.title) << "</h1>\n<p class=\"summary\">"
      << num(duration) << " s";
  if (!page.results.empty()) out << " · " << met << " of " << page.results.size() << " expectations met";
  out << " · hover a bar for its details</p>\n<p class=\"legend\">";
  for (const auto& [css, text] : kLegend) out << "<span class=\"key " << css << "\"></span>" << text << " ";
  out << "</p>\n";
  out << "<svg id=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
      << "\" viewBox=\"0 0 " << num(width) << " " << num(height) << "\" data-x0=\"" << num(x0) << "\" data-pps=\"" << pps
      << "\" data-top=\"" << num(kTop) << "\" data-lane-height=\"" << num(kLaneHeight) << "\">\n";
  for (std::size_t i = 0; i < lanes.size(); ++i)
    out << "<rect class=\"band-" << i % 2 << "\" x=\"0\" y=\"" << num(ys[i]) << "\" width=\"" << num(width) << "\" height=\""
        << num(kLaneHeight) << "\"/>\n";
  const double step = tick_step(pps);
  for (double t = 0; t <= duration + 1e-9; t += step)
    out << "<line class=\"tick\" x1=\"" << num(x(t)) << "\" y1=\"" << num(kTop - 6) << "\" x2=\"" << num(x(t)) << "\" y2=\""
        << num(height - 10) << "\"/><text class=\"tick-label\" x=\"" << num(x(t)) << "\" y=\"" << num(kTop - 16) << "\">"
        << (step < 1 ? num(t) : std::to_string(static_cast<long>(std::lround(t)))) << " s</text>\n";
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const TimelineLane& lane = lanes[i];
    const double top = ys[i], mid = top + kLaneHeight / 2;
    if (i > 0 && lane.group != lanes[i - 1].group)
      out << "<line class=\"group-line\" x1=\"0\" y1=\"" << num(top - kGroupGap / 2) << "\" x2=\"" << num(width) << "\" y2=\""
          << num(top - kGroupGap / 2) << "\"/>\n";
    out << "<g class=\"lane\" data-lane=\"" << xml_escape(lane.name) << "\" data-y=\"" << num(top) << "\"><g><title>"
        << xml_escape(lane.title) << "</title><text class=\"name\" x=\"6\" y=\"" << num(mid) << "\" data-w=\"" << num(x0 - 12) << "\">"
        << xml_escape(rough_fit(lane.name, x0 - 12)) << "</text></g>\n";
    // A label stops where the lane's next bar begins (a queued line's bar may run under the next one).
    std::vector<double> starts;
    for (const TimelineSpan& s : lane.spans) starts.push_back(s.from);
    std::sort(starts.begin(), starts.end());
    for (const TimelineSpan& s : lane.spans) {
      const double a = x(s.from), w = std::max(2.0, x(s.to) - a);
      const auto next = std::upper_bound(starts.begin(), starts.end(), s.from + 1e-9);
      const double room = next == starts.end() ? w : std::min(w, x(*next) - a);
      out << "<g class=\"span " << s.css << "\"><title>" << xml_escape(s.title) << "</title><rect x=\"" << num(a) << "\" y=\""
          << num(top + kBarInset) << "\" width=\"" << num(w) << "\" height=\"" << num(kLaneHeight - 2 * kBarInset) << "\"/>";
      if (!s.label.empty())
        out << "<text x=\"" << num(a + 3) << "\" y=\"" << num(mid) << "\" data-w=\"" << num(room - 6) << "\">"
            << xml_escape(rough_fit(s.label, room - 6)) << "</text>";
      out << "</g>\n";
    }
    for (const TimelineMark& m : lane.marks)
      out << "<g class=\"mark\"><title>" << xml_escape(m.title) << "</title><line class=\"" << m.css << "\" x1=\"" << num(x(m.t))
          << "\" y1=\"" << num(top + 1) << "\" x2=\"" << num(x(m.t)) << "\" y2=\"" << num(top + kLaneHeight - 1) << "\"/></g>\n";
    out << "</g>\n";
  }
  out << "</svg>\n<script>" << kScript << "</script>\n</body></html>\n";
  return out.str();
}

}  // namespace dubravka::kiosk
