// `herd generate`: turns the command line into GenerateOptions and writes the scenario to a file or stdout.
#include "generate.hpp"

#include "herd/dds/process.hpp"
#include "herd/generator.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

namespace herd::cli {

int generate(const GenerateArgs& args) {
  std::string text;
  try {
    GenerateOptions o;
    o.sheep = args.sheep;
    o.structure = parse_structure(args.structure);
    o.layout = parse_layout(args.layout);
    o.obstacles = args.obstacles;
    o.seed = parse_seed(args.seed);
    o.map = parse_map(args.map);
    o.start = parse_start(args.start);
    text = generate_scenario(o);
  } catch (const GenerateError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  if (args.out.empty()) {
    std::cout << text << std::flush;
    return std::cout ? 0 : kExitRuntime;
  }
  errno = 0;
  std::ofstream out(args.out, std::ios::binary | std::ios::trunc);
  if (out) out << text;
  if (out) out.close();
  if (!out) {
    const int err = errno;
    std::fprintf(stderr, "error: %s: cannot write the file%s%s\n", args.out.c_str(), err ? ": " : "",
                 err ? std::strerror(err) : "");
    return kExitRuntime;
  }
  std::printf("wrote %s (check it with: herd check %s)\n", args.out.c_str(), args.out.c_str());
  return 0;
}

}  // namespace herd::cli
