// vision_random_eval [--seed S] [--per-family N] [--joint TYPE]... [--threads T] [--clean|--disturbed] [--verbose]
//                    [--centre-line]:
// the extractor on N random scenes per simulated joint and condition; prints the
// markdown tables of docs/results/vision-accuracy.md. Default: the evaluation set.
// GCC 12 reports a false null dereference inside CLI11's string splitting.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <cstdio>

#include "random_eval.hpp"

using namespace seamtrack;

int main(int argc, char** argv) {
  CLI::App app{"vision_random_eval: the extractor on random simulator scenes"};
  test::EvalOptions o;
  std::vector<std::string> joints;
  bool clean_only = false, disturbed_only = false;
  app.add_option("--seed", o.set_seed, "scene set seed (evaluation set: 7700, tuning set: 1)");
  app.add_option("--per-family", o.per_family, "scenes per joint and condition")->check(CLI::Range(1, 1000000));
  app.add_option("--joint", joints, "simulated joint types (default: all, with the negatives flat and step)");
  app.add_flag("--clean", clean_only, "clean scenes only");
  app.add_flag("--disturbed", disturbed_only, "disturbed scenes only");
  app.add_option("--threads", o.threads, "worker threads")->check(CLI::Range(1, 64));
  bool no_auto = false;
  app.add_flag("--no-auto", no_auto, "leave out the `joint: auto` classification");
  app.add_flag("--verbose", o.verbose, "one line per frame that misses");
  app.add_flag("--centre-line", o.centre_line,
               "also score the centre line against the truth, per joint and disturbance");
  CLI11_PARSE(app, argc, argv);
  for (const auto& name : joints) {
    const auto j = test::sim_joint_named(name);
    if (!j) {
      std::fprintf(stderr, "vision_random_eval: --joint %s: not a simulated joint type\n", name.c_str());
      return 2;
    }
    o.joints.push_back(*j);
  }
  o.classify = !no_auto;
  o.clean = !disturbed_only;
  o.disturbed = !clean_only;
  test::print_markdown(test::evaluate(o), stdout);
  return 0;
}
