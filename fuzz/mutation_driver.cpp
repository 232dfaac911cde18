// The fuzz targets without libFuzzer: a seeded mutation loop around the same
// LLVMFuzzerTestOneInput, built with any compiler, so that ctest's bounded campaign runs in
// the default build. It has no coverage feedback: each execution is a seed of the corpus
// with a few stacked mutations (libFuzzer's kinds: bytes erased, inserted, changed, bits
// flipped, integers set to edge values, parts copied, crossed with another seed, dictionary
// tokens). The same seed and corpus give the same inputs on every run.
//
//   TARGET [--runs N] [--seed S] [--max-len L] [--timeout-s T] [--dict FILE]
//          [--crash-dir DIR] CORPUS...
//
// CORPUS: files or folders (read recursively). Each file runs once as it is, then N
// mutants. A crash (a signal, a sanitizer's report) or an execution longer than T seconds
// saves the input as DIR/crash-<target>-<n> (or hang-) and exits non-zero; rerun that file
// alone (`TARGET FILE --runs 0`) to see it again.
#include <fcntl.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Options {
  long runs = 1000;
  std::uint64_t seed = 1;
  std::size_t max_len = 0;  // 0: twice the largest seed, at least 4096
  double timeout_s = 20.0;
  std::string dict;
  std::string crash_dir = ".";
  std::vector<std::string> corpus;
};

[[noreturn]] void Usage(const char* program, const std::string& why) {
  std::cerr << program << ": " << why << "\nusage: " << program
            << " [--runs N] [--seed S] [--max-len L] [--timeout-s T] [--dict FILE]"
               " [--crash-dir DIR] CORPUS...\n";
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(argv[0], a + " needs a value");
      return argv[++i];
    };
    if (a == "--runs")
      o.runs = std::stol(value());
    else if (a == "--seed")
      o.seed = std::stoull(value());
    else if (a == "--max-len")
      o.max_len = std::stoul(value());
    else if (a == "--timeout-s")
      o.timeout_s = std::stod(value());
    else if (a == "--dict")
      o.dict = value();
    else if (a == "--crash-dir")
      o.crash_dir = value();
    else if (a.rfind("--", 0) == 0)
      Usage(argv[0], "unknown option " + a);
    else
      o.corpus.push_back(a);
  }
  if (o.corpus.empty()) Usage(argv[0], "no corpus given");
  return o;
}

Bytes ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

// Sorted, so that the campaign does not depend on the order the file system lists.
std::vector<Bytes> LoadCorpus(const std::vector<std::string>& roots, const char* program) {
  std::vector<std::filesystem::path> files;
  for (const std::string& root : roots) {
    if (std::filesystem::is_directory(root)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
    } else if (std::filesystem::is_regular_file(root)) {
      files.emplace_back(root);
    } else {
      Usage(program, root + ": no such file or folder");
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<Bytes> corpus;
  for (const auto& f : files) corpus.push_back(ReadFile(f));
  return corpus;
}

// libFuzzer's dictionary format: one token a line, `name="text"` or `"text"`, \\, \" and
// \xNN escapes; # starts a comment.
std::vector<Bytes> LoadDictionary(const std::string& file) {
  std::vector<Bytes> tokens;
  if (file.empty()) return tokens;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read the dictionary");
  for (std::string line; std::getline(in, line);) {
    const std::size_t open = line.find('"');
    const std::size_t close = line.rfind('"');
    if (line.empty() || line[0] == '#' || open == std::string::npos || close <= open) continue;
    Bytes token;
    for (std::size_t i = open + 1; i < close; ++i) {
      if (line[i] == '\\' && i + 1 < close && line[i + 1] == 'x' && i + 3 < close) {
        token.push_back(static_cast<std::uint8_t>(std::stoi(line.substr(i + 2, 2), nullptr, 16)));
        i += 3;
      } else if (line[i] == '\\' && i + 1 < close) {
        token.push_back(static_cast<std::uint8_t>(line[++i]));
      } else {
        token.push_back(static_cast<std::uint8_t>(line[i]));
      }
    }
    tokens.push_back(token);
  }
  return tokens;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, const std::vector<Bytes>& corpus,
          const std::vector<Bytes>& dictionary, std::size_t max_len)
      : rng_(seed), corpus_(corpus), dictionary_(dictionary), max_len_(max_len) {}

  Bytes Mutant() {
    Bytes b = corpus_[Below(corpus_.size())];
    const int stacked = 1 + static_cast<int>(Below(5));
    for (int i = 0; i < stacked; ++i) MutateOnce(&b);
    if (b.size() > max_len_) b.resize(max_len_);
    return b;
  }

 private:
  std::size_t Below(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  std::uint8_t AnyByte() { return static_cast<std::uint8_t>(Below(256)); }

  void MutateOnce(Bytes* b) {
    switch (Below(b->empty() ? 2 : 11)) {
      case 0:
        Insert(b, Bytes(1 + Below(8), AnyByte()));
        break;
      case 1:
        if (!dictionary_.empty()) Insert(b, dictionary_[Below(dictionary_.size())]);
        break;
      case 2:
        Erase(b);
        break;
      case 3:
        (*b)[Below(b->size())] = AnyByte();
        break;
      case 4:
        (*b)[Below(b->size())] ^= static_cast<std::uint8_t>(1u << Below(8));
        break;
      case 5:
        EdgeInteger(b);
        break;
      case 6:
        AsciiDigit(b);
        break;
      case 7:
        CopyPart(b);
        break;
      case 8:
        CrossOver(b);
        break;
      case 9:
        if (!dictionary_.empty()) Overwrite(b, dictionary_[Below(dictionary_.size())]);
        break;
      default:
        Insert(b, Bytes{AnyByte()});
        break;
    }
  }

  void Insert(Bytes* b, const Bytes& what) {
    b->insert(b->begin() + static_cast<long>(Below(b->size() + 1)), what.begin(), what.end());
  }
  void Overwrite(Bytes* b, const Bytes& what) {
    const std::size_t at = Below(b->size());
    for (std::size_t i = 0; i < what.size() && at + i < b->size(); ++i) (*b)[at + i] = what[i];
  }
  void Erase(Bytes* b) {
    const std::size_t at = Below(b->size());
    const std::size_t n = 1 + Below(std::min<std::size_t>(b->size() - at, 64));
    b->erase(b->begin() + static_cast<long>(at), b->begin() + static_cast<long>(at + n));
  }
  // A 1, 2, 4 or 8-byte integer of either byte order set to a value parsers trip over.
  void EdgeInteger(Bytes* b) {
    static const std::uint64_t kEdges[] = {0,
                                           1,
                                           0x7f,
                                           0x80,
                                           0xff,
                                           0x7fff,
                                           0x8000,
                                           0xffff,
                                           0x7fffffff,
                                           0x80000000,
                                           0xffffffff,
                                           0xffffffffffffffffull,
                                           0x7fffffffffffffffull};
    const std::size_t width = std::size_t{1} << Below(4);
    if (b->size() < width) return;
    const std::size_t at = Below(b->size() - width + 1);
    std::uint64_t v = kEdges[Below(std::size(kEdges))];
    if (Below(4) == 0) v -= 1 + Below(2);
    const bool big = Below(2) == 0;
    for (std::size_t i = 0; i < width; ++i) {
      (*b)[at + (big ? width - 1 - i : i)] = static_cast<std::uint8_t>(v >> (8 * i));
    }
  }
  // A digit of a text number changed, or a text number replaced by an edge value.
  void AsciiDigit(Bytes* b) {
    static const char* kNumbers[] = {"0",      "-1",   "1e308", "-1e308", "4294967296",
                                     "1e-320", ".nan", ".inf",  "-0",     "99999999999"};
    const std::size_t at = Below(b->size());
    for (std::size_t i = at; i < b->size(); ++i) {
      if ((*b)[i] >= '0' && (*b)[i] <= '9') {
        if (Below(2) == 0) {
          (*b)[i] = static_cast<std::uint8_t>('0' + Below(10));
        } else {
          const char* n = kNumbers[Below(std::size(kNumbers))];
          b->erase(b->begin() + static_cast<long>(i));
          b->insert(b->begin() + static_cast<long>(i), n, n + std::strlen(n));
        }
        return;
      }
    }
  }
  void CopyPart(Bytes* b) {
    const std::size_t from = Below(b->size());
    const std::size_t n = 1 + Below(std::min<std::size_t>(b->size() - from, 128));
    const Bytes part(b->begin() + static_cast<long>(from),
                     b->begin() + static_cast<long>(from + n));
    if (Below(2) == 0)
      Insert(b, part);
    else
      Overwrite(b, part);
  }
  void CrossOver(Bytes* b) {
    const Bytes& other = corpus_[Below(corpus_.size())];
    if (other.empty()) return;
    const std::size_t from = Below(other.size());
    const std::size_t n = 1 + Below(std::min<std::size_t>(other.size() - from, 256));
    Insert(b, Bytes(other.begin() + static_cast<long>(from),
                    other.begin() + static_cast<long>(from + n)));
  }

  std::mt19937_64 rng_;
  const std::vector<Bytes>& corpus_;
  const std::vector<Bytes>& dictionary_;
  std::size_t max_len_;
};

// What a crash handler needs, set before each execution (it may only call write()).
const std::uint8_t* g_input = nullptr;
std::size_t g_size = 0;
char g_crash_file[4096];
char g_hang_file[4096];
std::atomic<long> g_started_ms{-1};

void SaveInput(const char* file) {
  const int fd = ::open(file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  for (std::size_t done = 0; done < g_size;) {
    const ssize_t n = ::write(fd, g_input + done, g_size - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  const char note[] = "\nfuzz: the input is saved as ";
  (void)!::write(2, note, sizeof note - 1);
  (void)!::write(2, file, std::strlen(file));
  (void)!::write(2, "\n", 1);
}

void OnCrash(int signal) {
  SaveInput(g_crash_file);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

void OnSanitizerDeath() { SaveInput(g_crash_file); }

long NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// An execution that takes longer than the timeout is a hang: saved, and the campaign fails.
void StartWatchdog(double timeout_s) {
  std::thread([timeout_s] {
    while (true) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      const long started = g_started_ms.load();
      if (started >= 0 && NowMs() - started > static_cast<long>(timeout_s * 1000)) {
        SaveInput(g_hang_file);
        std::fprintf(stderr, "fuzz: an execution ran longer than %.1f s (a hang)\n", timeout_s);
        std::_Exit(3);
      }
    }
  }).detach();
}

// Each input in a buffer of its exact size, so that a sanitizer sees a read past its end.
void RunOne(const Bytes& input, long n, const std::string& crash_dir, const std::string& target) {
  std::uint8_t* exact = static_cast<std::uint8_t*>(std::malloc(input.empty() ? 1 : input.size()));
  if (!input.empty()) std::memcpy(exact, input.data(), input.size());
  g_input = exact;
  g_size = input.size();
  std::snprintf(g_crash_file, sizeof g_crash_file, "%s/crash-%s-%ld", crash_dir.c_str(),
                target.c_str(), n);
  std::snprintf(g_hang_file, sizeof g_hang_file, "%s/hang-%s-%ld", crash_dir.c_str(),
                target.c_str(), n);
  g_started_ms = NowMs();
  LLVMFuzzerTestOneInput(exact, input.size());
  g_started_ms = -1;
  std::free(exact);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  const std::string target = std::filesystem::path(argv[0]).filename().string();
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  const std::vector<Bytes> corpus = LoadCorpus(o.corpus, argv[0]);
  const std::vector<Bytes> dictionary = LoadDictionary(o.dict);
  std::size_t largest = 0;
  for (const Bytes& b : corpus) largest = std::max(largest, b.size());
  const std::size_t max_len = o.max_len != 0 ? o.max_len : std::max<std::size_t>(4096, 2 * largest);

  std::filesystem::create_directories(o.crash_dir);
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(s, OnCrash);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(OnSanitizerDeath);
  StartWatchdog(o.timeout_s);

  const auto start = std::chrono::steady_clock::now();
  long executions = 0;
  for (const Bytes& seed : corpus) RunOne(seed, executions++, o.crash_dir, target);
  Mutator mutator(o.seed, corpus, dictionary, max_len);
  for (long i = 0; i < o.runs && !corpus.empty(); ++i)
    RunOne(mutator.Mutant(), executions++, o.crash_dir, target);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%s: %ld executions (%zu seeds, %ld mutants, seed %llu) in %.1f s: no crash, no hang\n",
      target.c_str(), executions, corpus.size(), o.runs, static_cast<unsigned long long>(o.seed),
      seconds);
  return 0;
}
