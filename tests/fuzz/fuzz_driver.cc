// Deterministic mutation driver for tests/fuzz/*_fuzz.cc (see fuzz_driver.h).
#include "tests/fuzz/fuzz_driver.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

const char* kTokens[] = {"{",
                         "}",
                         "[",
                         "]",
                         ",",
                         ":",
                         "\"",
                         "null",
                         "true",
                         "false",
                         "-1",
                         "0",
                         "1e308",
                         "-1e-308",
                         "NaN",
                         "\"\\u0000\"",
                         "9999999999999999999",
                         "[]",
                         "{}",
                         "\"x\"",
                         "1.5",
                         "-0"};

std::string Mutate(std::string s, std::mt19937_64& rng) {
  const int rounds = 1 + static_cast<int>(rng() % 4);
  for (int r = 0; r < rounds; ++r) {
    const std::size_t pos = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (rng() % 6) {
      case 0:  // flip a byte
        if (!s.empty()) s[pos % s.size()] = static_cast<char>(rng() & 0xff);
        break;
      case 1:  // delete a run
        if (!s.empty()) s.erase(pos % s.size(), 1 + rng() % 8);
        break;
      case 2:  // insert a JSON token
        s.insert(pos, kTokens[rng() % (sizeof kTokens / sizeof *kTokens)]);
        break;
      case 3:  // duplicate a run
        if (!s.empty()) {
          const std::size_t a = pos % s.size();
          s.insert(a, s.substr(a, 1 + rng() % 16));
        }
        break;
      case 4:  // truncate
        s.resize(pos);
        break;
      default:  // replace a digit run by another number
        if (!s.empty()) {
          const std::size_t a = pos % s.size();
          if (std::isdigit(static_cast<unsigned char>(s[a]))) {
            s.replace(a, 1, std::to_string(static_cast<long long>(rng() % 2000) - 1000));
          }
        }
        break;
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  long iterations = 10000;
  unsigned long long seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--iterations")
      iterations = std::atol(argv[i + 1]);
    else if (a == "--seed")
      seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  std::vector<std::string> seeds;
  const std::filesystem::path dir = vigil::fuzz::SeedCorpusDir();
  if (std::filesystem::is_directory(dir)) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::ifstream f(e.path(), std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      seeds.push_back(s.str());
    }
  }
  std::sort(seeds.begin(), seeds.end());
  if (seeds.empty()) {
    std::fprintf(stderr, "fuzz: no seed inputs in %s (run from the source root)\n", dir.c_str());
    return 1;
  }
  std::mt19937_64 rng(seed);
  for (const auto& s : seeds) {
    vigil::fuzz::FuzzOne(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  for (long i = 0; i < iterations; ++i) {
    const std::string input = Mutate(seeds[rng() % seeds.size()], rng);
    vigil::fuzz::FuzzOne(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  }
  std::printf("fuzz: %ld mutated inputs from %zu seeds, no crash\n", iterations, seeds.size());
  return 0;
}
