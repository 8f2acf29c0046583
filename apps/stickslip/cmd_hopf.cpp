// stickslip hopf: every Hopf point of one parameter on an interval (Liu's criterion).
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/hopf.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "hopf", "Every Hopf point of one parameter on [FROM, TO]: scan of Delta_(n-1), refinement "
              "to ~1e-12, Liu's conditions, omega, transversality, eigenvalues");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of a HopfRequest (requests/hopf.hpp), as Python's arguments.
  auto a = std::make_shared<HopfRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    const ParamRange range = a->range();
    a->validate();
    start_computation();
    const HopfScan scan = a->run(p);
    const nlohmann::json summary = hopf_summary(p, *a, scan, argv());

    CsvTable t;
    std::vector<double> value, omega, trans, accepted;
    for (const auto* list : {&scan.points, &scan.rejected})
      for (const auto& h : *list) {
        value.push_back(h.value);
        omega.push_back(h.omega);
        trans.push_back(h.transversality);
        accepted.push_back(list == &scan.points ? 1.0 : 0.0);
      }
    const ParameterInfo& pinfo = p.set().info(p.index(range.param));
    t.add_column(pinfo.name, pinfo.unit, value);
    const OutputUnits u = output_units(p.model().info());  // none for a dimensionless model file
    const std::string ws = unit_suffix(u.angular);
    t.add_column("omega", u.angular, omega);
    t.add_column("transversality", "", trans);
    t.add_column("hopf", "", accepted);
    Outputs out;
    out.add_csv("hopf_points.csv", t);

    std::string text;
    for (const auto& h : scan.points) {
      text += fmt::format("Hopf point: {} = {} (omega = {}{}, dDelta/d{} = {}, first Lyapunov coefficient = {}: {})\n",
                          a->param, h.value, h.omega, ws, a->param, h.transversality,
                          h.first_lyapunov, to_string(h.criticality));
      if (!h.simple)
        text += fmt::format("  not simple: {} other eigenvalue(s) with Re >= 0 (Liu's criterion "
                            "does not apply; {})\n", h.unstable_others,
                            h.liu.reason.empty() ? "it holds" : h.liu.reason);
      else if (!h.liu_trusted)
        text += "  found from the eigenvalues; the characteristic polynomial is ill-conditioned "
                "here, so Liu's numbers are not trusted\n";
      if (h.lyapunov_status == LyapunovStatus::nonsmooth)
        text += "  the equilibrium lies on a kink of the vector field: no first Lyapunov "
                "coefficient\n";
    }
    for (const auto& h : scan.rejected)
      text += fmt::format("rejected zero: {} = {}: {}\n", a->param, h.value, h.liu.reason);
    for (const auto& ni : scan.neutral) {
      auto omegas = [](const std::vector<double>& w) {
        std::string s;
        for (double v : w) s += (s.empty() ? "" : ", ") + fmt::format("{}", v);
        return s;
      };
      text += fmt::format("neutral interval: {} in [{}, {}]: {} pair{} on the imaginary axis, no "
                          "crossing (omega = {}{} at {} = {}: {}; omega = {}{} at {} = {}: {})\n",
                          a->param, ni.from, ni.to, ni.pairs, ni.pairs == 1 ? "" : "s",
                          omegas(ni.omega_from), ws, a->param, ni.from, to_string(ni.from_end),
                          omegas(ni.omega_to), ws, a->param, ni.to, to_string(ni.to_end));
    }
    if (scan.points.empty() && scan.rejected.empty() && scan.neutral.empty())
      text += fmt::format("no zero of Delta_{} for {} in [{}, {}]\n", p.model().dim() - 1, a->param,
                          a->from, a->to);
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(20, setup);

}  // namespace
}  // namespace stickslip::cli
