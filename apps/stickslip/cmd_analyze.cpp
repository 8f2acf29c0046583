// stickslip analyze: everything about the equilibrium of the model at one parameter point.
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/analyze.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "analyze", "Equilibrium, Jacobian, characteristic polynomial, Hurwitz determinants, "
                 "Routh-Hurwitz verdict and eigenvalues at one parameter point");
  auto opt = std::make_shared<CommonOptions>();
  // An AnalyzeRequest (requests/analyze.hpp) has no fields: the parameters are all it takes.
  auto request = std::make_shared<AnalyzeRequest>();
  add_request_options(*sub, request);
  add_common_options(*sub, *opt);
  sub->callback([opt, request] {
    const Parameters p = resolve(*opt);
    start_computation();
    const LinearAnalysis a = request->run(p);
    const ModelInfo& model = p.model().info();
    const nlohmann::json summary = analyze_summary(p, a, argv());

    Outputs out;
    CsvTable eig;
    std::vector<double> re, im;
    for (const auto& e : a.eigenvalues) {
      re.push_back(e.real());
      im.push_back(e.imag());
    }
    const std::string rate = output_units(model).rate;  // none for a dimensionless model file
    eig.add_column("re", rate, re);
    eig.add_column("im", rate, im);
    out.add_csv("eigenvalues.csv", eig);
    CsvTable poly;
    std::vector<double> power, coeff;
    for (int i = 0; i < a.coefficients.size(); ++i) {
      power.push_back(static_cast<double>(a.coefficients.size() - 1 - i));
      coeff.push_back(a.coefficients(i));
    }
    poly.add_column("power", "", power);
    poly.add_column("coefficient", "1/s^(n-power)", coeff);
    out.add_csv("characteristic.csv", poly);

    std::string text = "equilibrium: " + state_text(a.equilibrium, model) + "\n";
    const Eigen::Index n = a.coefficients.size() - 1;
    text += fmt::format("characteristic polynomial: lambda^{}", n);
    for (Eigen::Index i = 1; i <= n; ++i) {
      const Eigen::Index degree = n - i;
      text += fmt::format(" + {}{}", a.coefficients(i),
                          degree == 0 ? "" : degree == 1 ? " lambda" : fmt::format(" lambda^{}", degree));
    }
    text += "\n";
    for (int k = 0; k < a.hurwitz.size(); ++k)
      text += fmt::format("Delta_{} = {}\n", k + 1, a.hurwitz(k));
    for (const auto& e : a.eigenvalues) text += fmt::format("eigenvalue {} {:+}i\n", e.real(), e.imag());
    if (!a.ok())
      text += "no verdict: " + a.message + "\n";
    else if (a.verdict == "routh_hurwitz")
      text += a.stable ? "stable (Routh-Hurwitz)\n"
                       : "unstable: " + a.conditions[a.failed_condition].name + " fails\n";
    else
      text += fmt::format("{} (eigenvalues: the characteristic polynomial's roots are {:.2g} off "
                          "the eigenvalues here, so its Routh-Hurwitz test is not trusted)\n",
                          a.stable ? "stable" : "unstable", a.polynomial_error);
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(10, setup);

}  // namespace
}  // namespace stickslip::cli
