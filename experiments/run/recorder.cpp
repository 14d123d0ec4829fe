#include "experiments/run/recorder.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "core/interrupt.hpp"
#include "core/io.hpp"

namespace usv {

const char* CsvRecorder::header() {
  return "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,tau_dr_hat,s1,s2,"
         "e_p,ue,ve,alpha_u,alpha_v,tau_u_cmd,tau_r_cmd,b_guarded,"
         "x_hat,y_hat,psi_hat,u_hat,v_hat,r_hat";
}

std::string CsvRecorder::header(const std::vector<std::string>& extra_names) {
  std::string h = header();
  for (const auto& n : extra_names) h += "," + n;
  return h;
}

CsvRecorder::CsvRecorder(const std::string& path, std::vector<std::string> extra_names)
    : path_(path), n_extra_(extra_names.size()) {
  if (n_extra_ > static_cast<std::size_t>(ControlDiagnostics::kMaxExtra))
    throw std::invalid_argument("CsvRecorder: more extra columns than ControlDiagnostics::kMaxExtra");
  f_ = open_for_writing(path);
  line_.reserve(1024);
  line_ = header(extra_names);
  line_ += '\n';
  try {
    write_all(f_, line_, path_);
  } catch (...) {
    std::fclose(f_);
    f_ = nullptr;
    throw;
  }
}

CsvRecorder::~CsvRecorder() {
  if (f_) std::fclose(f_);
}

void CsvRecorder::close() { close_file(f_, path_, true); }

namespace {
void put(std::string& out, double v) {
  if (!out.empty()) out += ',';
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
}  // namespace

void CsvRecorder::row_values(const Sample& s, std::size_t n_extra, double* out) {
  const double xe = s.x.eta[0] - s.ref.xd, ye = s.x.eta[1] - s.ref.yd;
  const double vals[] = {s.t, s.x.eta[0], s.x.eta[1], s.x.eta[2], s.x.nu[0], s.x.nu[1], s.x.nu[2], s.ref.xd,
                         s.ref.yd, s.tau[0], s.tau[2], s.tau_d[0], s.tau_d[1], s.tau_d[2], s.tau_d_hat[0],
                         s.tau_d_hat[1], s.tau_d_hat[2], s.diag.s1, s.diag.s2, std::sqrt(xe * xe + ye * ye),
                         s.diag.ue, s.diag.ve, s.diag.alpha_u, s.diag.alpha_v, s.tau_cmd[0], s.tau_cmd[2],
                         s.diag.b_guarded ? 1.0 : 0.0};
  std::size_t k = 0;
  for (double v : vals) out[k++] = v;
  const double nan = std::nan("");
  for (int i = 0; i < 3; ++i) out[k++] = s.has_state_estimate ? s.eta_hat[i] : nan;
  for (int i = 0; i < 3; ++i) out[k++] = s.has_state_estimate ? s.nu_hat[i] : nan;
  for (std::size_t i = 0; i < n_extra; ++i) out[k++] = s.diag.extra[i];
}

void CsvRecorder::on_sample(const Sample& s) {
  // The run loop calls every sink at each output sample: stop here on SIGINT/SIGTERM.
  throw_if_interrupted();
  line_.clear();
  double vals[kFixedColumns + ControlDiagnostics::kMaxExtra];
  row_values(s, n_extra_, vals);
  for (std::size_t i = 0; i < kFixedColumns + n_extra_; ++i) put(line_, vals[i]);
  line_ += '\n';
  write_all(f_, line_, path_);
}

}  // namespace usv
