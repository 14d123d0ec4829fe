// Sum-of-sinusoids disturbance per channel (paper eq. 49, eq. 50 are instances).
#include "disturbances/sinusoids.hpp"

#include <cmath>

namespace usv {

double SinusoidChannel::eval(double t) const {
  double sum = 0.0;
  for (const auto& k : terms) {
    const double th = k.omega * t + k.phase;
    sum += k.amplitude * (k.cosine ? std::cos(th) : std::sin(th));
  }
  return bias + scale * sum;
}

double SinusoidChannel::rate(double t) const {
  double sum = 0.0;
  for (const auto& k : terms) {
    const double th = k.omega * t + k.phase;
    sum += k.amplitude * k.omega * (k.cosine ? -std::sin(th) : std::cos(th));
  }
  return scale * sum;
}

SinusoidsDisturbance::SinusoidsDisturbance(std::array<SinusoidChannel, 3> ch) : ch_(std::move(ch)) {
  std::vector<Angle> angles;
  std::vector<TermRef> terms;
  std::vector<bool> need_sin, need_cos;
  for (int c = 0; c < 3; ++c) {
    term_begin_[c] = static_cast<int>(terms.size());
    bias_[c] = ch_[c].bias;
    scale_[c] = ch_[c].scale;
    for (const auto& k : ch_[c].terms) {
      std::size_t a = 0;
      while (a < angles.size() && !(angles[a].omega == k.omega && angles[a].phase == k.phase)) ++a;
      if (a == angles.size()) {
        angles.push_back({k.omega, k.phase, kSinOnly});
        need_sin.push_back(false);
        need_cos.push_back(false);
      }
      (k.cosine ? need_cos : need_sin)[a] = true;
      terms.push_back({k.amplitude, static_cast<int>(2 * a + (k.cosine ? 1 : 0))});
    }
  }
  term_begin_[3] = static_cast<int>(terms.size());
  flat_ = angles.size() <= static_cast<std::size_t>(kMaxAngles) && terms.size() <= static_cast<std::size_t>(kMaxTerms);
  if (!flat_) return;
  n_angles_ = static_cast<int>(angles.size());
  for (int a = 0; a < n_angles_; ++a) {
    angles_[a] = angles[a];
    angles_[a].need = need_sin[a] && need_cos[a] ? kBoth : need_sin[a] ? kSinOnly : kCosOnly;
  }
  for (std::size_t k = 0; k < terms.size(); ++k) terms_[k] = terms[k];
}

// The same sums as SinusoidChannel::eval, term by term in the same order, with
// each distinct angle's sin and cos computed once (bit for bit the same values:
// glibc's sincos is its sin and cos).
Vec3 SinusoidsDisturbance::eval(double t) const {
  if (!flat_) return {ch_[0].eval(t), ch_[1].eval(t), ch_[2].eval(t)};
  double val[2 * kMaxAngles];  // [sin, cos] of each angle, as needed
  const int n = n_angles_;
  for (int a = 0; a < n; ++a) {
    const Angle& g = angles_[a];
    const double th = g.omega * t + g.phase;
    double* v = val + 2 * a;
    if (g.need == kBoth) {
      ::sincos(th, &v[0], &v[1]);  // glibc (g++ defines _GNU_SOURCE): one call for both
    } else if (g.need == kSinOnly) {
      v[0] = std::sin(th);
    } else {
      v[1] = std::cos(th);
    }
  }
  return combine(val);
}

Vec3 SinusoidsDisturbance::combine(const double* val) const {
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    double sum = 0.0;
    for (int k = term_begin_[c]; k < term_begin_[c + 1]; ++k) sum += terms_[k].amplitude * val[terms_[k].slot];
    out[c] = bias_[c] + scale_[c] * sum;
  }
  return out;
}

std::unique_ptr<DisturbanceGridEvaluator> SinusoidsDisturbance::grid_evaluator(double step) const {
  if (!flat_ || !(step > 0) || !std::isfinite(step)) return nullptr;
  return std::make_unique<SinusoidsGridEvaluator>(*this, step);
}

SinusoidsGridEvaluator::SinusoidsGridEvaluator(const SinusoidsDisturbance& d, double step)
    : d_(d), h_(step), n_angles_(d.n_angles_), n_terms_(d.term_begin_[3]) {
  for (int a = 0; a < n_angles_; ++a) {
    double sh, ch;
    ::sincos(d_.angles_[a].omega * h_, &sh, &ch);
    rc_[2 * a] = rc_[2 * a + 1] = ch;
    rs_[2 * a] = sh;
    rs_[2 * a + 1] = -sh;
  }
  for (int c = 0; c < 3; ++c) {
    bias_[c] = d_.bias_[c];
    for (int k = d_.term_begin_[c]; k < d_.term_begin_[c + 1]; ++k)
      terms_[k] = {d_.scale_[c] * d_.terms_[k].amplitude, d_.terms_[k].slot, c};
  }
}

void SinusoidsGridEvaluator::anchor(double t) {  // noinline (header): eval stays a leaf
  // sin and cos of every angle (the recurrence needs both), glibc's.
  for (int a = 0; a < n_angles_; ++a) {
    const auto& g = d_.angles_[a];
    ::sincos(g.omega * t + g.phase, &val_[2 * a], &val_[2 * a + 1]);
  }
  ta_ = t;
  k_ = 0;
  ++anchors_;
}

Vec3 SinusoidsGridEvaluator::eval(double t) {
  const double next = ta_ + static_cast<double>(k_ + 1) * h_;
  if (k_ + 1 < kReanchor && std::fabs(t - next) <= kTimeTol * (std::fabs(t) + h_)) {
    const int n = n_angles_;
    for (int a = 0; a < n; ++a) {
      const double s = val_[2 * a], c = val_[2 * a + 1];
      val_[2 * a] = s * rc_[2 * a] + c * rs_[2 * a];
      val_[2 * a + 1] = c * rc_[2 * a + 1] + s * rs_[2 * a + 1];
    }
    ++k_;
    ++advances_;
  } else {
    anchor(t);
  }
  double out[3] = {bias_[0], bias_[1], bias_[2]};
  for (int k = 0; k < n_terms_; ++k) out[terms_[k].channel] += terms_[k].weight * val_[terms_[k].slot];
  return {out[0], out[1], out[2]};
}

Vec3 SinusoidsDisturbance::rate(double t) const { return {ch_[0].rate(t), ch_[1].rate(t), ch_[2].rate(t)}; }

std::unique_ptr<Disturbance> SinusoidsDisturbance::from_json(const json& j, const std::string& path) {
  if (!j.is_object()) throw InputError(path + ": must be a JSON object");
  ParamReader top(j, path);
  top.accept("type");
  std::array<SinusoidChannel, 3> ch;
  for (int c = 0; c < 3; ++c) {
    const json* cj = top.find(kSinusoidChannels[c]);
    if (!cj) continue;
    const std::string cpath = top.key_path(kSinusoidChannels[c]);
    if (!cj->is_object()) throw InputError(cpath + ": must be an object {scale, bias, terms}");
    ParamReader cr(*cj, cpath);
    cr("scale", ch[c].scale);
    cr("bias", ch[c].bias);
    if (const json* tj = cr.find("terms")) {
      if (!tj->is_array()) throw InputError(cpath + ".terms: must be an array");
      for (std::size_t i = 0; i < tj->size(); ++i) {
        const std::string tpath = cpath + ".terms." + std::to_string(i);
        const json& term = (*tj)[i];
        if (!term.is_object()) throw InputError(tpath + ": must be an object");
        ParamReader tr(term, tpath);
        SinusoidTerm k;
        std::string fn = "sin";
        tr("function", fn);
        require_one_of(tpath, "function", fn, {"sin", "cos"});
        k.cosine = fn == "cos";
        tr("amplitude", k.amplitude);
        tr("omega", k.omega);
        tr("phase", k.phase);
        tr.finish();
        ch[c].terms.push_back(k);
      }
    }
    cr.finish();
  }
  top.finish();
  return std::make_unique<SinusoidsDisturbance>(std::move(ch));
}

json SinusoidsDisturbance::to_json() const {
  json j;
  j["type"] = "sinusoids";
  for (int c = 0; c < 3; ++c) {
    json terms = json::array();
    for (const auto& k : ch_[c].terms)
      terms.push_back({{"function", k.cosine ? "cos" : "sin"},
                       {"amplitude", k.amplitude},
                       {"omega", k.omega},
                       {"phase", k.phase}});
    j[kSinusoidChannels[c]] = {{"scale", ch_[c].scale}, {"bias", ch_[c].bias}, {"terms", terms}};
  }
  return j;
}

Vec3 NoDisturbance::eval(double) const { return Vec3::Zero(); }
Vec3 NoDisturbance::rate(double) const { return Vec3::Zero(); }
json NoDisturbance::to_json() const { return json{{"type", "none"}}; }

}  // namespace usv
