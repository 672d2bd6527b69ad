// roamer_beam_render: renders one radar beam — its 12 range-Doppler maps before (log power) and
// after CA-CFAR (detections) — with the envelope, each pixel's chosen Doppler column and the
// consensus bin marked and the accept/reject reason written on it (the paper's filtering figure).
//
//   roamer_beam_render --beam-file beams.rbeam --index 12 --out beam12.png
//   roamer_beam_render --dataset datasets/default_s1 --index 500 --out beam500.png
// Options: --config radar_driver.yaml (DSP params; default: the source tree's), --margin BINS
// shown around the envelope (default 12), --scale N pixel replication (default 2), --full (whole
// map). A --beam-file is drawn with the waveform of its own header.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "beam_source.h"
#include "roamer/cli/cli.h"
#include "roamer/config/radar_yaml.h"
#include "roamer/formats/beam_file.h"
#include "roamer/radar/beam_processor.h"
#include "roamer/radar/beam_validator.h"

namespace {

using namespace roamer;

struct Args {
  std::string beam_file, dataset, out, config;
  long index = 0;
  int margin = 12;
  int scale = 2;
  bool full = false;
};

void AddOptions(CLI::App& app, Args* a) {
  auto* file = app.add_option("--beam-file", a->beam_file, "beam file (.rbeam)");
  auto* dataset = app.add_option("--dataset", a->dataset, "simulated dataset: the beam is synthesised");
  file->excludes(dataset);
  app.add_option("--index", a->index, "beam index (0-based)")->required()->check(cli::kUnsigned);
  app.add_option("--out", a->out, "PNG to write")->required();
  app.add_option("--config", a->config, "radar driver YAML (DSP params; default: the source tree's)");
  app.add_option("--margin", a->margin, "bins shown around the envelope")->capture_default_str()->check(cli::kUnsigned & CLI::Range(0, 4096));
  app.add_option("--scale", a->scale, "pixel replication")->capture_default_str()->check(cli::kUnsigned & CLI::Range(1, 8));
  app.add_flag("--full", a->full, "show the whole map");
}

cv::Scalar Bgr(int r, int g, int b) { return cv::Scalar(b, g, r); }

void Text(cv::Mat& img, const std::string& s, cv::Point p, double size, cv::Scalar c, int thick = 1) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(0, 0, 0), thick + 2, cv::LINE_AA);
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, size, c, thick, cv::LINE_AA);
}

int Run(const Args& a) {
  const std::string config =
      a.config.empty() ? std::string(ROAMER_SOURCE_CONFIG_DIR) + "/radar_driver.yaml" : a.config;
  const config::ParamReader reader = config::ParamReader::FromFile(config);
  radar::RadarProcessorParams params = config::LoadRadarProcessor(reader.Child("radar"));
  params.trim.cfar_envelope_only = false;  // show detections on the whole map (same inside)

  RadarWaveform wf;
  RadarBeam beam;
  if (!a.beam_file.empty()) {
    formats::BeamFileReader r;
    if (auto s = r.Open(a.beam_file); !s) throw std::runtime_error(s.reason);
    wf = r.Waveform();
    if (auto s = r.Read(static_cast<uint64_t>(a.index), &beam); !s) throw std::runtime_error(s.reason);
  } else {
    radar::RadarSourceParams sp;
    sp.kind = radar::BeamSourceKind::kSimulation;
    sp.dataset_dir = a.dataset;
    auto src = radar_driver::SimBeamSource::Open(sp);
    if (!src) throw std::runtime_error(src.reason);
    if (static_cast<uint64_t>(a.index) >= (*src)->beam_count())
      throw std::runtime_error("beam index out of range (" + std::to_string((*src)->beam_count()) +
                               " beams)");
    wf = (*src)->vehicle().radar_waveform;
    (*src)->SynthesizeBeam(static_cast<uint64_t>(a.index), &beam);
  }
  radar::BeamValidator validator(wf);
  const radar::ValidationResult v = validator.Check(beam);
  if (!v.ok()) throw std::runtime_error("beam rejected by the validator: " + v.detail);
  radar::BeamProcessor proc(params, wf);
  radar::BeamDetails d;
  const RadarVelocityMeasurement m = proc.Process(beam, &d);

  // Region shown: envelope ± margin (or the whole map).
  radar::CellRect view = d.envelope;
  if (a.full) view = radar::CellRect{0, wf.n_range, 0, wf.n_doppler};
  view.r0 = std::max(0, view.r0 - a.margin);
  view.r1 = std::min(wf.n_range, view.r1 + a.margin);
  view.k0 = std::max(0, view.k0 - a.margin);
  view.k1 = std::min(wf.n_doppler, view.k1 + a.margin);
  const int s = a.full ? 1 : a.scale;
  const int pw = view.cols() * s, ph = view.rows() * s;  // one panel
  const int label_h = 34, gap = 10, title_h = 80;
  const int cell_w = 2 * pw + gap, cell_h = ph + label_h;
  cv::Mat img(title_h + wf.pixel_rows * (cell_h + gap), wf.pixel_cols * (cell_w + 2 * gap),
              CV_8UC3, cv::Scalar(40, 40, 40));

  // Common log-power scale over the beam: from the median (noise) to the maximum.
  std::vector<float> db;
  db.reserve(beam.power.size() / 16);
  for (size_t i = 0; i < beam.power.size(); i += 16) db.push_back(10.f * std::log10(beam.power[i] + 1e-12f));
  std::nth_element(db.begin(), db.begin() + db.size() / 2, db.end());
  const float lo = db[db.size() / 2] - 3.f;
  float hi = lo + 1.f;
  for (float p : beam.power) hi = std::max(hi, 10.f * std::log10(p + 1e-12f));

  const cv::Scalar kEnvelope = Bgr(255, 255, 255), kChosen = Bgr(60, 220, 60),
                   kAbstain = Bgr(255, 170, 0), kConsensus = Bgr(255, 40, 40);
  for (int i = 0; i < wf.pixels(); ++i) {
    const int row = i / wf.pixel_cols, col = i % wf.pixel_cols;
    const int x0 = gap + col * (cell_w + 2 * gap), y0 = title_h + row * (cell_h + gap) + label_h;
    cv::Mat raw(view.rows(), view.cols(), CV_8UC1), det(view.rows(), view.cols(), CV_8UC1);
    const float* map = beam.pixel(i);
    const uint8_t* mask = d.detections.data() + static_cast<size_t>(i) * wf.cells_per_pixel();
    for (int r = view.r0; r < view.r1; ++r) {
      const int y = view.r1 - 1 - r;  // near range at the bottom
      for (int k = view.k0; k < view.k1; ++k) {
        const float x = 10.f * std::log10(map[static_cast<size_t>(r) * wf.n_doppler + k] + 1e-12f);
        raw.at<uint8_t>(y, k - view.k0) =
            static_cast<uint8_t>(std::clamp((x - lo) / (hi - lo), 0.f, 1.f) * 255.f);
        det.at<uint8_t>(y, k - view.k0) = mask[static_cast<size_t>(r) * wf.n_doppler + k] ? 255 : 0;
      }
    }
    cv::Mat raw_c, det_c;
    cv::applyColorMap(raw, raw_c, cv::COLORMAP_VIRIDIS);
    cv::cvtColor(det, det_c, cv::COLOR_GRAY2BGR);
    cv::resize(raw_c, raw_c, cv::Size(pw, ph), 0, 0, cv::INTER_NEAREST);
    cv::resize(det_c, det_c, cv::Size(pw, ph), 0, 0, cv::INTER_NEAREST);
    raw_c.copyTo(img(cv::Rect(x0, y0, pw, ph)));
    det_c.copyTo(img(cv::Rect(x0 + pw + gap, y0, pw, ph)));
    const radar::PixelDetail& px = d.pixels[i];
    for (int panel = 0; panel < 2; ++panel) {
      const int px0 = x0 + panel * (pw + gap);
      auto X = [&](double k) { return px0 + static_cast<int>((k - view.k0 + 0.5) * s); };
      auto Y = [&](double r) { return y0 + static_cast<int>((view.r1 - r) * s); };
      cv::rectangle(img, cv::Point(X(d.envelope.k0 - 0.5), Y(d.envelope.r1)),
                    cv::Point(X(d.envelope.k1 - 0.5), Y(d.envelope.r0)), kEnvelope, 1);
      if (px.best_bin >= 0)
        cv::line(img, cv::Point(X(px.best_bin), y0), cv::Point(X(px.best_bin), y0 + ph - 1),
                 px.voted ? kChosen : kAbstain, 1);
      if (d.consensus_bin >= 0) {
        for (int y = y0; y < y0 + ph; y += 8)  // dashed
          cv::line(img, cv::Point(X(d.consensus_bin), y), cv::Point(X(d.consensus_bin), std::min(y + 4, y0 + ph - 1)),
                   kConsensus, 2);
      }
    }
    char buf[200];
    std::snprintf(buf, sizeof(buf), "px%d az%+.1f el%+.1f %s %d (%d/%d det)", i,
                  wf.PixelAzimuth(beam.azimuth_rad, i) * 180 / M_PI,
                  wf.PixelElevation(beam.elevation_rad, i) * 180 / M_PI,
                  px.voted ? "bin" : (px.best_bin >= 0 ? "abstain" : "none"), px.best_bin,
                  px.best_count, px.detections_in_envelope);
    Text(img, buf, cv::Point(x0, y0 - 10), 0.42, px.voted ? kChosen : kAbstain);
  }
  char title[300];
  if (m.valid) {
    std::snprintf(title, sizeof(title),
                  "ACCEPTED  v_d = %+.3f m/s (bin %d), forward %.3f m/s, %d votes (min %d), %d/%d "
                  "pixels with detections",
                  m.radial_speed_mps, m.doppler_bin, m.forward_speed_mps, m.votes,
                  params.consensus.min_votes, m.pixels_with_detections, wf.pixels());
  } else {
    int voters = 0;
    for (const auto& px : d.pixels) voters += px.voted;
    std::snprintf(title, sizeof(title),
                  "REJECTED: %s  (best bin %d with %d votes, min %d; %d voting pixels, min %d; %d "
                  "with detections)",
                  ToString(m.reason), m.doppler_bin, m.votes, params.consensus.min_votes, voters,
                  params.consensus.min_pixels, m.pixels_with_detections);
  }
  Text(img, title, cv::Point(gap, 30), 0.7, m.valid ? kChosen : kConsensus, 2);
  char sub[300];
  std::snprintf(sub, sizeof(sub),
                "beam seq %u  stamp %lld ns  az %+.1f el %+.1f deg | left: log power, right: "
                "CA-CFAR H1 (Pfa %.0e) | white box: envelope | green/orange: pixel column "
                "(voted/abstained) | red dashed: consensus | near range at bottom",
                beam.seq, static_cast<long long>(beam.stamp_ns), beam.azimuth_rad * 180 / M_PI,
                beam.elevation_rad * 180 / M_PI, params.cfar.pfa);
  Text(img, sub, cv::Point(gap, 60), 0.45, Bgr(230, 230, 230));
  if (!cv::imwrite(a.out, img)) throw std::runtime_error("cannot write " + a.out);
  std::printf("%s: %s (v_d %.3f m/s, bin %d, votes %d)\n", a.out.c_str(), ToString(m.reason),
              m.radial_speed_mps, m.doppler_bin, m.votes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"Renders one radar beam's range-Doppler maps before and after CA-CFAR.", "roamer_beam_render"};
  AddOptions(app, &a);
  if (auto code = cli::Parse(app, argc, argv, 2)) return *code;
  if (a.beam_file.empty() == a.dataset.empty()) {
    std::cerr << "roamer_beam_render: give one of --beam-file or --dataset (see --help)\n";
    return 2;
  }
  try {
    return Run(a);
  } catch (const std::exception& e) {
    std::cerr << "roamer_beam_render: " << e.what() << "\n";
    return 1;
  }
}
