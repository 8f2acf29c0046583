// stickslip eigen: eigenvalues against one parameter, tracked continuously (paper Figs. 8, 9).
#include <fmt/format.h>

#include "commands.hpp"
#include "request_options.hpp"
#include "stickslip/requests/eigen.hpp"
#include "stickslip/io/chart_tables.hpp"
#include "stickslip/io/results_json.hpp"
#include "stickslip/linear/eigen_track.hpp"
#include "stickslip/io/summaries.hpp"

namespace stickslip::cli {
namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "eigen", "Eigenvalues of the Jacobian at the equilibrium against one parameter, tracked "
               "continuously (one column pair per branch)");
  auto opt = std::make_shared<CommonOptions>();
  // The options are the fields of an EigenRequest (requests/eigen.hpp), as Python's arguments.
  auto a = std::make_shared<EigenRequest>();
  add_request_options(*sub, a);
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    const Parameters p = resolve(*opt);
    start_computation();
    const EigenTrack track = a->run(p);
    Outputs out;
    out.add_csv("eigenvalues.csv", eigen_track_table(track, a->param, p.set(), output_units(p.model().info()).rate));
    const nlohmann::json summary = eigen_summary(p, track, argv());
    std::string text = fmt::format("{} samples of {} in [{}, {}]; eigenvalues.csv in --out\n", a->n,
                                   a->param, a->from, a->to);
    out.commit(*opt, summary, text);
  });
}

STICKSLIP_COMMAND(40, setup);

}  // namespace
}  // namespace stickslip::cli
