// seam-bench SUITE [google-benchmark flags]: runs one benchmark suite.
#include <cstdio>
#include <cstring>
#include <vector>

#include "suite.hpp"

namespace seamtrack::bench {
std::map<std::string, SuiteFn>& suites() {
  static std::map<std::string, SuiteFn> s;
  return s;
}
}  // namespace seamtrack::bench

int main(int argc, char** argv) {
  auto& suites = seamtrack::bench::suites();
  const auto usage = [&] {
    std::fprintf(stderr, "usage: seam-bench SUITE [--benchmark_filter=RE] [--benchmark_format=json] ...\nsuites:");
    for (const auto& [name, fn] : suites) std::fprintf(stderr, " %s", name.c_str());
    std::fprintf(stderr, "\n");
  };
  if (argc < 2 || argv[1][0] == '-') {
    usage();
    return 2;
  }
  const auto it = suites.find(argv[1]);
  if (it == suites.end()) {
    std::fprintf(stderr, "seam-bench: unknown suite '%s'\n", argv[1]);
    usage();
    return 2;
  }
  it->second();
  // Hand the remaining flags to Google Benchmark, with argv[0] kept.
  std::vector<char*> args{argv[0]};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
