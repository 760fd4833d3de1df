// `counterswarm perimeter curves RUNS OUT`: summary.csv and SVG learning curves of a folder
// of training runs (or of one run); the logic is eval/learning_curves.h.
#include <cstdio>
#include <memory>
#include <string>

#include "command.h"
#include "counterswarm/eval/learning_curves.h"

namespace counterswarm::app {
namespace {

struct CurvesOptions {
  std::string runs_dir, out_dir, title = "Perimeter defense: mean episodic team reward";
};

void SetupCurves(CLI::App& cmd) {
  auto o = std::make_shared<CurvesOptions>();
  cmd.add_option("runs_dir", o->runs_dir,
                 "a folder of perimeter train run directories, or one run directory")
      ->required();
  cmd.add_option("out_dir", o->out_dir, "where summary.csv, curves.svg and the metrics go")
      ->required();
  cmd.add_option("--title", o->title, "plot title")->capture_default_str();
  cmd.callback([o] {
    const std::string csv = eval::WriteCurvesSummary(o->runs_dir, o->out_dir, o->title);
    std::printf("%s", csv.c_str());
    std::printf("wrote %s (summary.csv, curves.svg, curves_mean.svg, the runs' metrics CSVs)\n",
                o->out_dir.c_str());
  });
}

RegisterCommand curves_command("perimeter", "curves",
                               "Summarise training runs: summary.csv and SVG learning curves",
                               SetupCurves);

}  // namespace
}  // namespace counterswarm::app
