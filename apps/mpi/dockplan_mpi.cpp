// dockplan-mpi: one MPI rank of `mpirun -n N dockplan sweep SWEEP --mpi` (dockplan execs this).
//
// Work sharing: rank 0 hands out candidate indices one at a time to whichever rank asks
// (candidates can differ in cost by 100×, so a fixed split would leave ranks idle), analyses
// candidates itself on a second thread, gathers every result and has its analysis child write
// the outputs, in candidate order, so the bytes are those of a one-process run. Only the main
// thread calls MPI (MPI_THREAD_FUNNELED). Each rank's analyses run in one `dockplan sweep
// --worker` child (see the note in CMakeLists.txt), spoken to one line per message.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

// MPI's C API only: the C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Args {
  std::string sweep, out, dockplan;
  int threads = 1;
  bool no_cache = false, quiet = false;
};

// The rank's `dockplan sweep --worker` child: lines to its stdin, lines from its stdout.
class AnalysisChild {
 public:
  explicit AnalysisChild(const Args& a) {
    std::vector<std::string> args{a.dockplan, "sweep", a.sweep, "--worker", "--quiet", "--out", a.out,
                                  "--threads", std::to_string(a.threads)};
    if (a.no_cache) args.emplace_back("--no-cache");
    int to_child[2], from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) throw std::runtime_error("cannot create pipes");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
    for (const int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) posix_spawn_file_actions_addclose(&actions, fd);
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int spawned = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(to_child[0]);
    close(from_child[1]);
    if (spawned != 0) throw std::runtime_error("cannot start " + a.dockplan);
    in_ = fdopen(to_child[1], "w");
    out_ = fdopen(from_child[0], "r");
  }
  ~AnalysisChild() {
    if (in_ != nullptr) std::fclose(in_);
    if (out_ != nullptr) std::fclose(out_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  void send(const std::string& line) {
    std::fputs(line.c_str(), in_);
    std::fputc('\n', in_);
    std::fflush(in_);
  }
  // The next line; throws when the child has exited (it printed its error on stderr).
  std::string receive() {
    std::string line;
    for (int c; (c = std::fgetc(out_)) != EOF;) {
      if (c == '\n') return line;
      line += static_cast<char>(c);
    }
    throw std::runtime_error("the analysis process stopped (its error is above)");
  }

 private:
  pid_t pid_ = -1;
  FILE* in_ = nullptr;
  FILE* out_ = nullptr;
};

constexpr int kTagResult = 1;  // worker → 0: a result's JSON ("" for the first request)
constexpr int kTagFailed = 2;  // worker → 0: what went wrong, naming the candidate
constexpr int kTagAssign = 3;  // 0 → worker: a candidate index, -1 to stop
constexpr int kTagStats = 4;   // worker → 0: its waits for the next candidate, µs

std::string candidate_id(int index) {
  char id[32];
  std::snprintf(id, sizeof id, "c%04d", index);
  return id;
}

// The next message to rank 0. A finished rank's wait times (kTagStats, doubles) can arrive while
// others still work; they are appended to waits and the next message is taken.
std::string receive_text(int* source, int* tag, std::vector<double>* waits, int* stats) {
  while (true) {
    // Polled, not MPI_Probe: OpenMPI's blocking probe spins, and rank 0's own analysis needs that
    // core. Each poll costs rank 0's analysis a wake-up, so the interval grows from 0.05 ms to
    // kMaxPoll while nothing arrives: requests come in bursts at candidate ends, and a rank's wait
    // stays at most 2 ms, well under 1 % of a candidate's analysis (0.5 s and more).
    constexpr auto kMaxPoll = std::chrono::microseconds(2000);
    MPI_Status status;
    auto poll = std::chrono::microseconds(50);
    for (int ready = 0; MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &ready, &status), !ready;) {
      std::this_thread::sleep_for(poll);
      poll = std::min(poll * 2, kMaxPoll);
    }
    const bool is_stats = status.MPI_TAG == kTagStats;
    int count = 0;
    MPI_Get_count(&status, is_stats ? MPI_DOUBLE : MPI_CHAR, &count);
    if (is_stats) {
      std::vector<double> w(static_cast<std::size_t>(count));
      MPI_Recv(w.data(), count, MPI_DOUBLE, status.MPI_SOURCE, kTagStats, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      waits->insert(waits->end(), w.begin(), w.end());
      ++*stats;
      continue;
    }
    std::string text(static_cast<std::size_t>(count), '\0');
    MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    *source = status.MPI_SOURCE;
    *tag = status.MPI_TAG;
    return text;
  }
}

int worker(AnalysisChild& child) {
  std::string message;  // the first request carries no result
  std::vector<double> waits_us;
  while (true) {
    const auto asked = Clock::now();
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    int index = -1;
    MPI_Recv(&index, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    waits_us.push_back(seconds_since(asked) * 1e6);
    try {
      child.send("analyze " + std::to_string(index));
      message = child.receive();
    } catch (const std::exception& e) {
      const std::string what = candidate_id(index) + ": " + e.what();
      MPI_Send(what.data(), static_cast<int>(what.size()), MPI_CHAR, 0, kTagFailed, MPI_COMM_WORLD);
      return 1;
    }
  }
  MPI_Send(waits_us.data(), static_cast<int>(waits_us.size()), MPI_DOUBLE, 0, kTagStats, MPI_COMM_WORLD);
  return 0;
}

int coordinator(AnalysisChild& child, int total, int ranks, const Args& args) {
  const auto started = Clock::now();
  std::vector<std::optional<std::string>> results(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // results, local_error
  std::string local_error;
  std::thread local([&] {  // rank 0's own share, through its child
    for (int c; !stop && (c = next++) < total;) {
      try {
        child.send("analyze " + std::to_string(c));
        auto line = child.receive();
        const std::lock_guard lock(mutex);
        results[static_cast<std::size_t>(c)] = std::move(line);
      } catch (const std::exception& e) {
        const std::lock_guard lock(mutex);
        local_error = candidate_id(c) + " (rank 0): " + e.what();
        stop = true;
      }
    }
  });
  // Whatever ends this function, rank 0's analysis thread is stopped and joined first.
  struct Joiner {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Joiner() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } joiner{local, stop};
  std::size_t bytes = 0, messages = 0;
  std::vector<double> waits;
  int stats = 0;
  for (int active = ranks - 1; active > 0;) {
    int source = 0, tag = 0;
    const std::string text = receive_text(&source, &tag, &waits, &stats);
    if (tag == kTagFailed) {
      std::cerr << "dockplan sweep: error: rank " << source << " failed on " << text << "\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    bytes += text.size() + sizeof(int);
    if (!text.empty()) {
      const auto index = nlohmann::json::parse(text).at("index").get<std::size_t>();
      ++messages;
      const std::lock_guard lock(mutex);
      results.at(index) = text;
    }
    const int c = stop ? total : next++;
    const int index = c < total ? c : -1;
    if (index >= 0 && !args.quiet) {
      std::cerr << "sweep: rank " << source << " works on " << candidate_id(c) << " (" << seconds_since(started) << " s)\n";
    }
    MPI_Send(&index, 1, MPI_INT, source, kTagAssign, MPI_COMM_WORLD);
    if (index < 0) --active;
  }
  local.join();
  if (!local_error.empty()) throw std::runtime_error(local_error);
  for (; stats < ranks - 1; ++stats) {
    MPI_Status status;
    MPI_Probe(MPI_ANY_SOURCE, kTagStats, MPI_COMM_WORLD, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &count);
    std::vector<double> w(static_cast<std::size_t>(count));
    MPI_Recv(w.data(), count, MPI_DOUBLE, status.MPI_SOURCE, kTagStats, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    waits.insert(waits.end(), w.begin(), w.end());
  }
  child.send("write " + std::to_string(total));
  for (const auto& r : results) child.send(*r);
  for (std::string line; (line = child.receive()) != "done";) std::cout << line << "\n";
  std::cout << "mpi: " << ranks << (ranks == 1 ? " rank" : " ranks") << ", " << seconds_since(started) << " s wall";
  if (messages > 0) {
    std::sort(waits.begin(), waits.end());
    std::cout << "; " << bytes / messages << " bytes sent per candidate; a rank's wait for its next candidate: median "
              << waits[waits.size() / 2] << " us, max " << waits.back() << " us";
  }
  std::cout << std::endl;
  return 0;
}

int run(const Args& args) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = 0;
  try {
    if (provided < MPI_THREAD_FUNNELED) throw std::runtime_error("this MPI does not provide MPI_THREAD_FUNNELED");
    AnalysisChild child(args);
    const std::string first = child.receive();  // "candidates N" once the sweep file checked out
    int total = -1;
    if (std::sscanf(first.c_str(), "candidates %d", &total) != 1) throw std::runtime_error("unexpected: " + first);
    if (rank == 0 && !args.quiet) std::cerr << "sweep: " << total << " candidates over " << ranks << " ranks\n";
    code = rank == 0 ? coordinator(child, total, ranks, args) : worker(child);
  } catch (const std::exception& e) {
    std::cerr << "dockplan sweep: error: rank " << rank << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dockplan-mpi: an MPI rank of `dockplan sweep --mpi` (run that instead)"};
  Args args;
  app.add_option("sweep", args.sweep)->required();
  app.add_option("--out", args.out)->required();
  app.add_option("--worker", args.dockplan, "the dockplan executable that analyses")->required();
  app.add_option("--threads", args.threads);
  app.add_flag("--no-cache", args.no_cache);
  app.add_flag("--quiet", args.quiet);
  CLI11_PARSE(app, argc, argv);
  return run(args);
}
