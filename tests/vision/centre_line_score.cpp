#include "centre_line_score.hpp"

#include <algorithm>
#include <cmath>

namespace seamtrack::test {

void CentreLineScore::add(const CentreLineScore& o) {
  frames += o.frames;
  lit += o.lit, covered += o.covered, missing += o.missing, centres += o.centres, false_centres += o.false_centres;
  error_px.insert(error_px.end(), o.error_px.begin(), o.error_px.end());
}

double CentreLineScore::median_px() const {
  if (error_px.empty()) return NAN;
  std::vector<float> e = error_px;
  const auto k = e.size() / 2;
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
  return e[k];
}

CentreLineScore score_centre_line(const vision::CentreLine& line, const sim::GroundTruth& truth) {
  constexpr int kReach = 4;  // truth columns either side searched for the nearest truth point
  CentreLineScore s;
  s.frames = 1;
  const int w = static_cast<int>(truth.centre_v.size());
  auto tv = [&](int u) { return truth.centre_v[static_cast<std::size_t>(u)]; };
  auto given = [&](int u) {
    const auto st = line.state[static_cast<std::size_t>(u)];
    return u >= line.first && u <= line.last &&
           (st == vision::CentreState::measured || st == vision::CentreState::interpolated);
  };
  for (int u = 0; u < w; ++u) {
    const auto ui = static_cast<std::size_t>(u);
    const bool lit = !std::isnan(tv(u)) && truth.centre_intensity[ui] >= CentreLineScore::kLit;
    if (lit) ++s.lit;
    if (!given(u)) {
      s.missing += lit;
      continue;
    }
    ++s.centres;
    // Distance to the truth polyline (segments between consecutive truth columns
    // nearby): on a steep stripe the column cut's centre is off the truth column's v.
    const double pu = line.u[ui], pv = line.v[ui];
    double best = 1e9;
    for (int k = std::max(0, u - kReach); k <= std::min(w - 1, u + kReach); ++k) {
      if (std::isnan(tv(k))) continue;
      best = std::min(best, std::hypot(pu - k, pv - tv(k)));
      if (k + 1 >= w || std::isnan(tv(k + 1))) continue;
      const double dv = tv(k + 1) - tv(k);
      const double t = std::clamp(((pu - k) + (pv - tv(k)) * dv) / (1 + dv * dv), 0.0, 1.0);
      best = std::min(best, std::hypot(pu - k - t, pv - tv(k) - t * dv));
    }
    s.error_px.push_back(static_cast<float>(best));
    if (lit && best <= CentreLineScore::kOnPx) ++s.covered;
    if (best > CentreLineScore::kFalsePx) ++s.false_centres;
  }
  return s;
}

namespace {

std::string fwhm_bin(double fwhm) { return fwhm < 5 ? "FWHM 3-5" : fwhm < 8 ? "FWHM 5-8" : "FWHM 8-12"; }

void row(std::FILE* out, const std::string& key, const CentreLineScore& s) {
  std::fprintf(out, "| %s | %d | %.1f %% | %.1f %% | %.2f %% | %.3f |\n", key.c_str(), s.frames, 100 * s.coverage(),
               s.lit ? 100.0 * double(s.missing) / double(s.lit) : 0.0, 100 * s.false_rate(), s.median_px());
}

}  // namespace

void CentreLineReport::add(const sim::RandomDraw& d, const std::string& label, const CentreLineScore& one) {
  by_family[std::string(sim::to_string(d.joint))].add(one);
  by_fwhm[fwhm_bin(d.fwhm_px)].add(one);
  const std::pair<bool, const char*> flags[] = {{d.arc && !d.arc_beside, "arc over the seam"},
                                                {d.arc && d.arc_beside, "arc beside the seam"},
                                                {d.spatter, "spatter"},
                                                {d.smoke, "smoke"},
                                                {d.reflection, "reflection"},
                                                {d.dropout, "dropout"},
                                                {d.dirt, "dirt"},
                                                {d.scrap, "scrap"},
                                                {!d.disturbed(), "none"}};
  for (const auto& [on, name] : flags)
    if (on) by_disturbance[name].add(one);
  frames.push_back({label, one.coverage(), one.false_rate()});
}

void CentreLineReport::add(const CentreLineReport& o) {
  for (const auto& [k, v] : o.by_family) by_family[k].add(v);
  for (const auto& [k, v] : o.by_disturbance) by_disturbance[k].add(v);
  for (const auto& [k, v] : o.by_fwhm) by_fwhm[k].add(v);
  frames.insert(frames.end(), o.frames.begin(), o.frames.end());
}

void CentreLineReport::print(std::FILE* out, int worst) const {
  const char* head =
      "| %s | frames | lit columns within 1 px | lit columns without a centre | false centres | median error px |\n"
      "|---|---|---|---|---|---|\n";
  CentreLineScore all;
  std::fprintf(out, "\nCentre line against the truth, by joint:\n\n");
  std::fprintf(out, head, "joint");
  for (const auto& [k, s] : by_family) row(out, k, s), all.add(s);
  row(out, "all", all);
  std::fprintf(out, "\nBy disturbance (a frame under each it has):\n\n");
  std::fprintf(out, head, "disturbance");
  for (const auto& [k, s] : by_disturbance) row(out, k, s);
  std::fprintf(out, "\nBy stripe width:\n\n");
  std::fprintf(out, head, "FWHM px");
  for (const auto& [k, s] : by_fwhm) row(out, k, s);
  if (worst <= 0) return;
  std::vector<Worst> f = frames;
  const auto n = std::min<std::size_t>(std::size_t(worst), f.size());
  std::partial_sort(f.begin(), f.begin() + std::ptrdiff_t(n), f.end(),
                    [](const Worst& a, const Worst& b) { return a.false_rate > b.false_rate; });
  std::fprintf(out, "\nMost false centres:\n");
  for (std::size_t i = 0; i < n; ++i)
    std::fprintf(out, "  %s: false %.1f %%, within 1 px %.1f %%\n", f[i].label.c_str(), 100 * f[i].false_rate,
                 100 * f[i].coverage);
  std::partial_sort(f.begin(), f.begin() + std::ptrdiff_t(n), f.end(),
                    [](const Worst& a, const Worst& b) { return a.coverage < b.coverage; });
  std::fprintf(out, "\nLeast covered:\n");
  for (std::size_t i = 0; i < n; ++i)
    std::fprintf(out, "  %s: within 1 px %.1f %%, false %.1f %%\n", f[i].label.c_str(), 100 * f[i].coverage,
                 100 * f[i].false_rate);
}

}  // namespace seamtrack::test
