// summary.md and summary.json of a peristalsis report (declared in peristalsis_report.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "libgeom/core/atomic_file.hpp"
#include "libsolver/analysis/peristalsis_report.hpp"

namespace gisim::solver {

namespace {

namespace fs = std::filesystem;

std::string num(double x, const char* format = "%.4g") {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

std::string bold(Verdict v) { return "**" + to_string(v) + "**"; }

/// A JSON number, or null where it is not finite (JSON has no NaN or infinity).
nlohmann::json jnum(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json verdict_json(Verdict v, const std::string& reason) {
  return {{"verdict", to_string(v)}, {"pass", v == Verdict::Pass}, {"reason", reason}};
}

/// The observations in summary order: JSON key, title.
struct Entry {
  const char* key;
  const char* title;
  Verdict verdict;
  const std::string* reason;
};

std::vector<Entry> entries(const PeristalsisReport& rep) {
  return {{"contraction_travels", "The contraction travels with the schedule", rep.travel.verdict, &rep.travel.reason},
          {"retrograde_jet", "A retrograde jet at the ring during the wave", rep.jet.verdict, &rep.jet.reason},
          {"ring_flux_balance", "The flux through each wave plane fills the cavity beyond it", rep.ring_flux.verdict,
           &rep.ring_flux.reason},
          {"pyloric_flux_balance", "Flux through the pyloric section = outflow over the hold", rep.flux.verdict,
           &rep.flux.reason},
          {"pylorus_closure", "The held pylorus closes as far as the static wall", rep.pylorus.verdict,
           &rep.pylorus.reason},
          {"outflow_volume_balance", "Some volume leaves, and the cavity loses what leaves", rep.outflow.verdict,
           &rep.outflow.reason},
          {"wall_det_F", "The wall stays nearly incompressible", rep.wall.verdict, &rep.wall.reason},
          {"energy_budget", "The energy budget closes", rep.energy.verdict, &rep.energy.reason},
          {"nothing_unphysical", "Nothing unphysical", rep.physical.verdict, &rep.physical.reason}};
}

nlohmann::json summary_json(const PeristalsisReport& rep) {
  using nlohmann::json;
  json planes = json::array(), ring = json::array();
  const auto& tr = rep.travel;
  for (const auto& p : tr.planes)
    planes.push_back({{"plane", p.plane},
                      {"position_m", p.position_m},
                      {"t_avg_s", p.t_avg_s},
                      {"t_min_area_s", p.t_min_area_s},
                      {"lag_s", p.lag_s},
                      {"min_relative_area", jnum(p.min_relative_area)},
                      {"window_covered", p.window_covered},
                      {"timed", p.timed}});
  for (const auto& r : tr.ring)
    ring.push_back({{"plane", r.plane}, {"t_start_s", r.t_start_s}, {"t_end_s", r.t_end_s}});
  const auto& jet = rep.jet;
  const auto& fx = rep.flux;
  const auto& py = rep.pylorus;
  const auto& out = rep.outflow;
  const auto& wall = rep.wall;
  const auto& en = rep.energy;
  const auto& ph = rep.physical;

  json travel = verdict_json(tr.verdict, tr.reason);
  travel.update({{"times_increasing", tr.times_increasing},
                 {"max_abs_lag_s", tr.max_abs_lag_s},
                 {"timed_planes", tr.timed_planes},
                 {"measured_speed_m_s", jnum(tr.measured_speed_m_s)},
                 {"schedule_speed_m_s", jnum(tr.schedule_speed_m_s)},
                 {"speed_ratio", jnum(tr.speed_ratio)},
                 {"lag_tolerance_s", tr.lag_tolerance_s},
                 {"min_contraction", tr.min_contraction},
                 {"speed_ratio_tolerance", tr.speed_ratio_tolerance},
                 {"planes", planes},
                 {"ring", ring}});
  json jet_j = verdict_json(jet.verdict, jet.reason);
  jet_j.update({{"wave_start_s", jet.wave_start_s},
                {"wave_end_s", jet.wave_end_s},
                {"wave_time_s", jet.wave_time_s},
                {"retrograde_time_s", jet.retrograde_time_s},
                {"retrograde_time_fraction", jet.retrograde_time_fraction},
                {"retrograde_time_fraction_tolerance", jet.tolerance},
                {"ring_volume_m3", jet.ring_volume_m3},
                {"peak_retrograde_speed_m_s", jnum(jet.peak_retrograde_speed_m_s)},
                {"peak_retrograde_time_s", jet.peak_retrograde_time_s},
                {"peak_retrograde_plane", jet.peak_retrograde_plane},
                {"peak_retrograde_min_speed_m_s", jnum(jet.peak_retrograde_min_speed_m_s)},
                {"peak_retrograde_min_time_s", jet.peak_retrograde_min_time_s},
                {"peak_retrograde_min_plane", jet.peak_retrograde_min_plane}});
  json balances = json::array();
  for (const auto& b : fx.balances) {
    json bj = verdict_json(b.verdict, b.reason);
    bj.update({{"name", b.name},
               {"flux", b.flux_label},
               {"target", b.target_label},
               {"flux_integral_m3", jnum(b.flux_integral_m3)},
               {"target_m3", jnum(b.target_m3)},
               {"error_relative", jnum(b.error_relative)},
               {"tolerance", b.tolerance}});
    balances.push_back(bj);
  }
  json flux = verdict_json(fx.verdict, fx.reason);
  flux.update({{"t_start_s", fx.t_start_s}, {"t_end_s", fx.t_end_s}, {"balances", balances}});
  json distal = json::array();
  for (const auto& b : rep.ring_flux.planes)
    distal.push_back({{"plane", b.plane},
                      {"max_error_m3", jnum(b.max_error_m3)},
                      {"max_error_time_s", b.max_error_time_s},
                      {"swing_m3", jnum(b.swing_m3)},
                      {"error_relative", jnum(b.error_relative)}});
  json ring_flux = verdict_json(rep.ring_flux.verdict, rep.ring_flux.reason);
  ring_flux.update({{"worst_plane", rep.ring_flux.worst_plane},
                    {"max_error_relative", jnum(rep.ring_flux.max_error_relative)},
                    {"tolerance", rep.ring_flux.tolerance},
                    {"planes", distal}});
  json pylorus = verdict_json(py.verdict, py.reason);
  pylorus.update({{"plane", py.plane},
                  {"hold_start_s", py.hold_start_s},
                  {"hold_end_s", py.hold_end_s},
                  {"rest_area_m2", py.rest_area_m2},
                  {"diameter_m", py.diameter_m},
                  {"kernel_support_m", py.kernel_support_m},
                  {"resolved", py.resolved},
                  {"mean_relative_area", jnum(py.mean_relative_area)},
                  {"tolerance", py.tolerance}});
  if (py.reference)
    pylorus.update({{"reference",
                     {{"rest_area_m2", py.reference->rest_area_m2},
                      {"static_area_m2", py.reference->static_area_m2},
                      {"t_s", py.reference->t_s},
                      {"converged", py.reference->converged}}},
                    {"static_relative_area", jnum(py.static_relative_area)},
                    {"closure_error", jnum(py.closure_error)}});
  else
    pylorus["reference"] = nullptr;
  json outflow = verdict_json(out.verdict, out.reason);
  outflow.update({{"resolved", py.resolved},
                  {"initial_volume_m3", jnum(out.initial_volume_m3)},
                  {"final_volume_m3", jnum(out.final_volume_m3)},
                  {"volume_change_m3", jnum(out.volume_change_m3)},
                  {"outflow_m3", jnum(out.outflow_m3)},
                  {"max_outflow_m3", jnum(out.max_outflow_m3)},
                  {"outflow_fraction_of_initial_volume", jnum(out.outflow_fraction)},
                  {"max_balance_error_m3", jnum(out.max_balance_error_m3)},
                  {"max_balance_error_time_s", out.max_balance_error_time_s},
                  {"max_balance_error_relative", jnum(out.max_balance_error_relative)},
                  {"end_balance_error_relative", jnum(out.end_balance_error_relative)},
                  {"balance_tolerance", out.tolerance}});
  json wall_j = verdict_json(wall.verdict, wall.reason);
  wall_j.update({{"max_J_deviation_p01", jnum(wall.max_J_deviation_p01)},
                 {"max_J_deviation_p50", jnum(wall.max_J_deviation_p50)},
                 {"max_J_deviation_p99", jnum(wall.max_J_deviation_p99)},
                 {"max_J_deviation_p99_time_s", wall.max_J_deviation_p99_time_s},
                 {"min_det_F", jnum(wall.min_det_F)},
                 {"min_det_F_time_s", wall.min_det_F_time_s},
                 {"J_deviation_p99_tolerance", wall.tolerance}});
  json energy = verdict_json(en.verdict, en.reason);
  energy.update({{"initial_energy_J", jnum(en.initial_energy_J)},
                 {"final_energy_J", jnum(en.final_energy_J)},
                 {"final_activation_work_J", jnum(en.final_activation_work_J)},
                 {"max_activation_work_J", jnum(en.max_activation_work_J)},
                 {"final_viscous_dissipation_J", jnum(en.final_viscous_dissipation_J)},
                 {"final_residual_J", jnum(en.final_residual_J)},
                 {"max_abs_residual_J", jnum(en.max_abs_residual_J)},
                 {"max_abs_residual_time_s", en.max_abs_residual_time_s},
                 {"max_abs_residual_relative", jnum(en.max_abs_residual_relative)},
                 {"has_closure_terms", en.has_closure_terms},
                 {"final_advection_work_J", jnum(en.final_advection_work_J)},
                 {"final_projection_loss_J", jnum(en.final_projection_loss_J)},
                 {"max_abs_closed_residual_J", jnum(en.max_abs_closed_residual_J)},
                 {"max_abs_closed_residual_time_s", en.max_abs_closed_residual_time_s},
                 {"max_abs_closed_residual_relative", jnum(en.max_abs_closed_residual_relative)},
                 {"closure_tolerance", en.closure_tolerance}});
  json physical = verdict_json(ph.verdict, ph.reason);
  physical.update({{"all_finite", ph.all_finite},
                   {"rows_with_inverted_elements", ph.rows_with_inverted_elements},
                   {"max_inverted_elements", jnum(ph.max_inverted_elements)},
                   {"min_det_F", jnum(wall.min_det_F)},
                   {"max_total_energy_J", jnum(ph.max_total_energy_J)},
                   {"max_total_energy_time_s", ph.max_total_energy_time_s},
                   {"final_total_energy_J", jnum(ph.final_total_energy_J)}});

  json cost = {{"source", rep.cost.from_run_summary ? "run_summary.json" : "diagnostics.csv"},
               {"total_steps", rep.cost.total_steps},
               {"steps", rep.cost.steps},
               {"wall_s", rep.cost.wall_s},
               {"wall_per_step_s", rep.cost.wall_per_step_s}};
  if (const auto& s = rep.cost.summary) {
    const double stepping = s->wall_s - s->setup_s;
    const auto share = [&](double x) { return jnum(stepping > 0 ? x / stepping : 0); };
    cost.update({{"final_time_s", s->final_time_s},
                 {"setup_s", s->setup_s},
                 {"threads", s->threads},
                 {"peak_rss_bytes", s->peak_rss_bytes},
                 {"cells", s->cells},
                 {"structure_nodes", s->structure_nodes},
                 {"structure_elements", s->structure_elements},
                 {"seconds",
                  {{"structure_forces_s", s->structure_forces_s},
                   {"coupling_s", s->coupling_s},
                   {"fluid_s", s->fluid_s},
                   {"output_s", s->output_s}}},
                 {"share_of_stepping",
                  {{"structure_forces", share(s->structure_forces_s)},
                   {"coupling", share(s->coupling_s)},
                   {"fluid", share(s->fluid_s)},
                   {"output", share(s->output_s)}}}});
  }
  json failed = json::array(), not_judged = json::array();
  for (const Entry& e : entries(rep)) {
    if (e.verdict == Verdict::Fail) failed.push_back(e.key);
    if (e.verdict == Verdict::NotJudged) not_judged.push_back(e.key);
  }
  return {{"run_dir", rep.dir},
          {"rows", rep.rows},
          {"final_time_s", rep.final_time_s},
          {"h_m", rep.h_m},
          {"verdict", to_string(rep.overall())},
          {"pass", rep.overall() == Verdict::Pass},
          {"failed", failed},
          {"not_judged", not_judged},
          {"contraction_travels", travel},
          {"retrograde_jet", jet_j},
          {"ring_flux_balance", ring_flux},
          {"pyloric_flux_balance", flux},
          {"pylorus_closure", pylorus},
          {"outflow_volume_balance", outflow},
          {"wall_det_F", wall_j},
          {"energy_budget", energy},
          {"nothing_unphysical", physical},
          {"cost", cost}};
}

std::string summary_markdown(const PeristalsisReport& rep) {
  std::ostringstream md;
  const std::vector<Entry> list = entries(rep);
  long pass = 0, fail = 0, not_judged = 0;
  for (const Entry& e : list) (e.verdict == Verdict::Pass ? pass : e.verdict == Verdict::Fail ? fail : not_judged)++;
  md << "# Gastric peristalsis (Example 1): observations\n\n"
     << "Run folder: `" << rep.dir << "`, " << rep.rows << " rows, t = 0 .. " << num(rep.final_time_s)
     << " s, grid h = " << num(1000 * rep.h_m) << " mm"
     << (rep.cost.from_run_summary ? "" : " (unfinished: no run_summary.json; judged on the rows so far)") << ".\n\n"
     << "**Overall: " << to_string(rep.overall()) << "** - " << pass << " passed, " << fail << " failed, " << not_judged
     << " not judged"
     << (not_judged ? " (NOT JUDGED = this run cannot tell: the grid does not resolve what is measured, or a "
                      "reference is missing; it is not a pass)"
                    : "")
     << ".\n\n";
  for (std::size_t i = 0; i < list.size(); ++i)
    md << "- " << bold(list[i].verdict) << " " << i + 1 << ". " << list[i].title << ": " << *list[i].reason << "\n";

  const auto& tr = rep.travel;
  md << "\n## 1. The contraction travels: " << bold(tr.verdict) << "\n\n"
     << "Minimum of the relative lumen area A(t)/A(0) per Gaussian-activated plane. Pass: at least two planes "
        "narrow by "
     << num(100 * tr.min_contraction) << "% (timed), their minima in order toward the pylorus, every |lag| < "
     << num(tr.lag_tolerance_s)
     << " s, and the ring speed (least-squares slope of the position along the "
        "centerline vs the time of minimum) within "
     << num(100 * tr.speed_ratio_tolerance) << "% of the schedule's (the same slope vs t_avg).\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| timed planes | " << tr.timed_planes << " |\n"
     << "| minima in order | " << (tr.times_increasing ? "yes" : "no") << " |\n"
     << "| max abs(lag) [s] | " << num(tr.max_abs_lag_s) << " |\n"
     << "| ring speed measured [cm/s] | " << num(100 * tr.measured_speed_m_s) << " |\n"
     << "| ring speed of the schedule [cm/s] | " << num(100 * tr.schedule_speed_m_s) << " |\n"
     << "| ratio | " << num(tr.speed_ratio) << " |\n\n"
     << "| plane | position [cm] | t_avg [s] | time of min area [s] | lag [s] | min A/A0 | timed |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& p : tr.planes)
    md << "| " << p.plane << " | " << num(100 * p.position_m) << " | " << num(p.t_avg_s) << " | " << num(p.t_min_area_s)
       << " | " << num(p.lag_s) << " | " << num(p.min_relative_area) << " | "
       << (p.timed            ? "yes"
           : p.window_covered ? "no (too weak)"
                              : "no (window after the last row)")
       << " |\n";
  md << "\nContracting ring during the wave (Gaussian plane of smallest A/A0):\n\n| plane | from t [s] | to t [s] "
        "|\n|---|---|---|\n";
  for (const auto& r : tr.ring) md << "| " << r.plane << " | " << num(r.t_start_s) << " | " << num(r.t_end_s) << " |\n";

  const auto& jet = rep.jet;
  md << "\n## 2. The retrograde jet: " << bold(jet.verdict) << "\n\n"
     << "Axial velocity is along the fundus-to-pylorus normal; retrograde = negative. Judged inside the wave, t = "
     << num(jet.wave_start_s) << " .. " << num(jet.wave_end_s)
     << " s (first t_a .. last t_b). Pass: the mean flow at the ring is retrograde more than "
     << num(100 * jet.tolerance, "%.0f")
     << "% of that time (time-weighted) and the net volume through the ring is retrograde.\n\n"
     << "| quantity | value | t [s] | plane |\n|---|---|---|---|\n"
     << "| share of the wave's time with retrograde ring mean | " << num(jet.retrograde_time_fraction, "%.3f") << " ("
     << num(jet.retrograde_time_s) << " of " << num(jet.wave_time_s) << " s) | | |\n"
     << "| net volume through the ring, int axial_mean * area dt [m^3] | " << num(jet.ring_volume_m3) << " | | |\n"
     << "| peak retrograde mean speed at the ring [cm/s] | " << num(100 * jet.peak_retrograde_speed_m_s) << " | "
     << num(jet.peak_retrograde_time_s) << " | " << jet.peak_retrograde_plane << " |\n"
     << "| peak of -axial_min over Gaussian planes [cm/s] | " << num(100 * jet.peak_retrograde_min_speed_m_s) << " | "
     << num(jet.peak_retrograde_min_time_s) << " | " << jet.peak_retrograde_min_plane << " |\n";

  const auto& rf = rep.ring_flux;
  md << "\n## 3. Ring flux: " << bold(rf.verdict) << "\n\n"
     << "V_i = cavity volume beyond plane i (toward the pylorus), Q_i = axial_mean * area through it, Q_out the "
        "outflow rate: V_i(t) - V_i(0) = int_0^t (Q_i - Q_out) dt. Pass: the largest error over time, relative to "
        "the largest change of V_i, <= "
     << num(100 * rf.tolerance, "%.0f") << "% at every wave plane.\n\n"
     << "| plane | max error [m^3] | at t [s] | max abs(V_i - V_i(0)) [m^3] | relative |\n|---|---|---|---|---|\n";
  for (const auto& b : rf.planes)
    md << "| " << b.plane << " | " << num(b.max_error_m3) << " | " << num(b.max_error_time_s) << " | "
       << num(b.swing_m3) << " | " << num(b.error_relative) << " |\n";

  const auto& fx = rep.flux;
  md << "\n## 4. Pyloric flux over the hold: " << bold(fx.verdict) << "\n\n"
     << "Over the hold, t = " << num(fx.t_start_s) << " .. " << num(fx.t_end_s)
     << " s; Q = axial_mean * area through a section (m^3/s, positive toward the pylorus). Pass: each "
        "balance within its tolerance; not judged where the IB kernel is wider than the pylorus.\n\n"
     << "| balance | flux integral [m^3] | should equal [m^3] | rel. error | tolerance | verdict |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& b : fx.balances)
    md << "| " << b.name << " (" << b.flux_label << " vs " << b.target_label << ") | " << num(b.flux_integral_m3)
       << " | " << num(b.target_m3) << " | " << num(b.error_relative) << " | " << num(b.tolerance) << " | "
       << bold(b.verdict) << " |\n";

  const auto& py = rep.pylorus;
  md << "\n## 5. The pylorus closure: " << bold(py.verdict) << "\n\n"
     << "Pass: the closure 1 - A/A0 of the pyloric section, averaged over the hold, within "
     << num(100 * py.tolerance, "%.0f") << "% of the closure of the wall's static equilibrium (no fluid).\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| pylorus plane | " << py.plane << " |\n"
     << "| hold [s] | " << num(py.hold_start_s) << " .. " << num(py.hold_end_s) << " |\n"
     << "| rest diameter d = 2 sqrt(A0/pi) [cm] | " << num(100 * py.diameter_m) << " |\n"
     << "| kernel support [cm] | " << num(100 * py.kernel_support_m) << (py.resolved ? " (resolved)" : " (unresolved)")
     << " |\n"
     << "| mean A/A0 over the hold | " << num(py.mean_relative_area) << " |\n";
  if (py.reference)
    md << "| static A/A0 (t = " << num(py.reference->t_s) << " s) | " << num(py.static_relative_area) << " |\n"
       << "| closure error | " << num(py.closure_error) << " |\n";
  else
    md << "| static A/A0 | missing |\n";

  const auto& out = rep.outflow;
  md << "\n## 6. Outflow and volume balance: " << bold(out.verdict) << "\n\n"
     << "Pass: outflow > 0 and max over time of abs(V(t) - V(0) + Q(t)) <= " << num(100 * out.tolerance)
     << "% of max Q (Q the cumulative outflow through the open end); not judged where the IB kernel is wider than "
        "the pylorus.\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| initial cavity volume V0 [m^3] | " << num(out.initial_volume_m3) << " |\n"
     << "| final cavity volume [m^3] | " << num(out.final_volume_m3) << " |\n"
     << "| volume change dV [m^3] | " << num(out.volume_change_m3) << " |\n"
     << "| cumulative outflow Q [m^3] | " << num(out.outflow_m3) << " |\n"
     << "| Q / V0 | " << num(out.outflow_fraction) << " |\n"
     << "| max abs(V - V0 + Q) / max Q | " << num(out.max_balance_error_relative)
     << " at t = " << num(out.max_balance_error_time_s) << " s |\n"
     << "| at the end, abs(dV + Q) / max Q | " << num(out.end_balance_error_relative) << " |\n";

  const auto& wall = rep.wall;
  md << "\n## 7. The wall's det F: " << bold(wall.verdict) << "\n\n"
     << "Percentiles over the elements of abs(det F - 1), their maxima over time. Pass: max P99 <= "
     << num(wall.tolerance) << ".\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| max P1 | " << num(wall.max_J_deviation_p01) << " |\n"
     << "| max P50 | " << num(wall.max_J_deviation_p50) << " |\n"
     << "| max P99 | " << num(wall.max_J_deviation_p99) << " at t = " << num(wall.max_J_deviation_p99_time_s)
     << " s |\n"
     << "| min det F | " << num(wall.min_det_F) << " at t = " << num(wall.min_det_F_time_s) << " s |\n";

  const auto& en = rep.energy;
  md << "\n## 8. Energy budget: " << bold(en.verdict) << "\n\n"
     << "E = fluid kinetic (whole box, the wall included) + elastic energy; W_act = int activation power dt; D = "
        "-int viscous power dt; residual = E - E(0) - W_act + D, which is the scheme's numerical dissipation: A = "
        "int advection power dt (the limited upwind advection's, <= 0) and P = the energy the projections removed. "
        "Pass: the budget with them closes, max abs(residual - A + P) <= "
     << num(100 * en.closure_tolerance)
     << "% of max W_act (not judged for a run without those columns). The numerical dissipation itself is "
        "reported, not judged: it shrinks with h (see the convergence study).\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| E(0) [J] | " << num(en.initial_energy_J) << " |\n"
     << "| E(end) [J] | " << num(en.final_energy_J) << " |\n"
     << "| W_act(end) [J] | " << num(en.final_activation_work_J) << " |\n"
     << "| max W_act [J] | " << num(en.max_activation_work_J) << " |\n"
     << "| D(end) [J] | " << num(en.final_viscous_dissipation_J) << " |\n"
     << "| residual(end) [J] | " << num(en.final_residual_J) << " |\n"
     << "| max abs(residual) [J] | " << num(en.max_abs_residual_J) << " at t = " << num(en.max_abs_residual_time_s)
     << " s |\n"
     << "| max abs(residual) / max W_act | " << num(en.max_abs_residual_relative) << " |\n";
  if (en.has_closure_terms)
    md << "| A(end) = int advection power dt (numerical dissipation) [J] | " << num(en.final_advection_work_J)
       << " |\n| P(end) = energy the projections removed [J] | " << num(en.final_projection_loss_J)
       << " |\n| max abs(residual - A + P) [J] | " << num(en.max_abs_closed_residual_J)
       << " at t = " << num(en.max_abs_closed_residual_time_s)
       << " s |\n| max abs(residual - A + P) / max W_act (pass: <= " << num(en.closure_tolerance) << ") | "
       << num(en.max_abs_closed_residual_relative) << " |\n";

  const auto& ph = rep.physical;
  md << "\n## 9. Nothing unphysical: " << bold(ph.verdict) << "\n\n"
     << "| quantity | value |\n|---|---|\n"
     << "| all values finite | " << (ph.all_finite ? "yes" : "no") << " |\n"
     << "| rows with inverted elements | " << ph.rows_with_inverted_elements << " (max "
     << num(ph.max_inverted_elements) << " elements) |\n"
     << "| max total energy (elastic + fluid KE) [J] | " << num(ph.max_total_energy_J)
     << " at t = " << num(ph.max_total_energy_time_s) << " s |\n"
     << "| final total energy [J] | " << num(ph.final_total_energy_J) << " |\n";

  const auto& c = rep.cost;
  md << "\n## Cost\n\nFrom " << (c.from_run_summary ? "run_summary.json" : "diagnostics.csv (run unfinished)")
     << ".\n\n| quantity | value |\n|---|---|\n"
     << "| steps (whole run) | " << c.total_steps << " |\n"
     << "| steps timed (a resumed run: its last segment) | " << c.steps << " |\n| wall time of those [s] | "
     << num(c.wall_s) << " |\n"
     << "| wall time per step, setup excluded [s] | " << num(c.wall_per_step_s) << " |\n";
  if (const auto& s = c.summary) {
    const double stepping = s->wall_s - s->setup_s;
    const auto part = [&](const char* name, double x) {
      md << "| " << name << " [s] (share of stepping) | " << num(x) << " ("
         << num(stepping > 0 ? 100 * x / stepping : 0, "%.1f") << " %) |\n";
    };
    md << "| setup [s] | " << num(s->setup_s) << " |\n| threads | " << s->threads << " |\n"
       << "| peak memory [MiB] | " << num(s->peak_rss_bytes / (1024.0 * 1024.0), "%.1f") << " |\n"
       << "| fluid cells | " << s->cells << " |\n| structure nodes / elements | " << s->structure_nodes << " / "
       << s->structure_elements << " |\n";
    part("structure forces", s->structure_forces_s);
    part("coupling", s->coupling_s);
    part("fluid", s->fluid_s);
    part("output", s->output_s);
  }
  return md.str();
}

void write_text(const fs::path& path, const std::string& text) {
  core::write_atomically(path.string(), [&](std::ostream& o) { o << text; });
}

}  // namespace

void write_peristalsis_summary(const PeristalsisReport& report, const std::string& out_dir) {
  write_text(fs::path(out_dir) / "summary.md", summary_markdown(report));
  write_text(fs::path(out_dir) / "summary.json", summary_json(report).dump(2) + "\n");
}

}  // namespace gisim::solver
