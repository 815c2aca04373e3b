// vigil_bench_dds_floor: what a lock-step costs in Fast DDS alone, with no vigil logic. One world
// and N - 1 members on one host, with the set's profile (deploy/profiles/vigil.xml: the same
// transports, QoS and heartbeats) and the set's own Clock and StepDone types: the world writes
// Clock{k}, every member answers StepDone{k}, the world waits for all of them and goes on. That is
// the least any step of a set with a coordinating world needs (a vigil set also carries its
// agents' states, sensor reports and the logger's reads), so its steps/s bound a set's from above.
// Prints one table row per size: steps/s, CPU and context switches per step of all the processes
// (from /proc), with the member's lock-step in its own thread, as vigil's processes have it, and
// answered from Fast DDS's listener thread instead ("inline").
//   usage: vigil_bench_dds_floor [--processes 11,27,51] [--steps 3000] [--domain 212]
//                                [--profile deploy/profiles/vigil.xml]
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vigil.h"
#include "vigilPubSubTypes.h"

extern char** environ;

namespace {

namespace fdds = eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

struct Options {
  std::vector<int> processes{11, 27, 51};
  std::uint64_t steps = 3000;
  int domain = 212;
  std::string profile = "deploy/profiles/vigil.xml";
  // Member mode (the benchmark starts itself so): --member NAME --run ID [--inline]. The topics
  // carry the run's id, so that members left by another run never count.
  std::string member;
  std::string run = std::to_string(getpid());
  bool inline_answer = false;
};

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr,
               "vigil_bench_dds_floor: %s\nusage: vigil_bench_dds_floor [--processes 11,27,51] "
               "[--steps 3000] [--domain 212] [--profile deploy/profiles/vigil.xml]\n",
               why.c_str());
  std::exit(2);
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--processes") {
        o.processes.clear();
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
          o.processes.push_back(std::stoi(item));
      } else if (a == "--steps") {
        o.steps = std::stoull(value());
      } else if (a == "--domain") {
        o.domain = std::stoi(value());
      } else if (a == "--profile") {
        o.profile = value();
      } else if (a == "--member") {
        o.member = value();
      } else if (a == "--run") {
        o.run = value();
      } else if (a == "--inline") {
        o.inline_answer = true;
      } else {
        Usage("unknown option '" + a + "'");
      }
    } catch (const std::logic_error&) {
      Usage("'" + a + "' expects a number");
    }
  }
  for (const int n : o.processes)
    if (n < 2 || n > 200) Usage("--processes: each size between 2 and 200");
  if (o.steps < 10) Usage("--steps: at least 10");
  if (o.domain < 0 || o.domain > 232) Usage("--domain: 0..232");
  if (!std::ifstream(o.profile).good()) Usage("profile '" + o.profile + "' not found");
  return o;
}

/// One participant with the set's profiles, a writer of one topic and a reader of the other.
struct Participant {
  fdds::DomainParticipant* participant = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;

  Participant(const Options& o, const std::string& name, bool world,
              fdds::DataReaderListener* listener) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(o.profile) != RC::RETCODE_OK) Usage("bad profile");
    fdds::DomainParticipantQos qos;
    factory->get_participant_qos_from_profile("vigil_participant", qos);
    qos.name(name);
    participant = factory->create_participant(static_cast<fdds::DomainId_t>(o.domain), qos);
    if (participant == nullptr)
      Usage("cannot create a participant on domain " + std::to_string(o.domain));
    fdds::TypeSupport clock(new vigil_idl::ClockPubSubType());
    fdds::TypeSupport done(new vigil_idl::StepDonePubSubType());
    clock.register_type(participant);
    done.register_type(participant);
    auto* clock_topic = participant->create_topic("floor/" + o.run + "/Clock",
                                                  clock.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* done_topic = participant->create_topic("floor/" + o.run + "/StepDone",
                                                 done.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* pub = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    auto* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    writer = pub->create_datawriter_with_profile(world ? clock_topic : done_topic, "vigil_writer");
    reader = sub->create_datareader_with_profile(world ? done_topic : clock_topic, "vigil_reader",
                                                 listener);
    if (writer == nullptr || reader == nullptr) Usage("the profile's writer or reader failed");
  }
  ~Participant() {
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
};

/// A member: answers every Clock with its StepDone, from its own thread (as vigil's lock-step
/// thread does) or from the listener.
class Member : public fdds::DataReaderListener {
 public:
  explicit Member(const Options& o) : o_(o), p_(o, o.member, false, this) {}

  int Run() {
    const pid_t parent = getppid();
    std::unique_lock lock(mutex_);
    for (;;) {
      // A member whose benchmark died goes too.
      if (!cv_.wait_for(lock, std::chrono::seconds(1),
                        [&] { return pending_ > answered_ || final_; })) {
        if (getppid() != parent) return 1;
        continue;
      }
      if (final_) {
        // Members leave one after another, 30 ms apart: when ~50 participants of simple
        // discovery leave at once, Fast DDS 2.9.1 can abort on an assertion in the lease check
        // of a record that another departure just cleared (PDP.cpp:1140; docs/runtime.md,
        // "Teardown").
        lock.unlock();
        std::this_thread::sleep_for(std::chrono::milliseconds(30) * Index());
        return 0;
      }
      const std::uint64_t next = pending_;  // step + 1 of the latest Clock
      lock.unlock();
      Answer(next - 1);
      lock.lock();
      answered_ = next;
    }
  }

  /// The member's number (its name is "member/N").
  int Index() const { return std::stoi(o_.member.substr(o_.member.find('/') + 1)); }

  void on_data_available(fdds::DataReader* reader) override {
    vigil_idl::Clock c;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&c, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (o_.inline_answer && !c.final()) {
        Answer(c.step());
        continue;
      }
      {
        std::lock_guard lock(mutex_);
        if (c.final()) final_ = true;
        pending_ = c.step() + 1;
      }
      cv_.notify_one();
    }
  }

 private:
  void Answer(std::uint64_t step) {
    vigil_idl::StepDone d;
    d.participant(o_.member);
    d.step(step);
    d.stamp().step(step);
    d.stamp().source(o_.member);
    d.stamp().seq(++seq_);
    p_.writer->write(&d);
  }

  const Options& o_;
  Participant p_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t pending_ = 0, answered_ = 0, seq_ = 0;  // Clock step + 1
  bool final_ = false;
};

/// The world: counts each step's StepDones in the listener and wakes its thread once all came.
class World : public fdds::DataReaderListener {
 public:
  World(const Options& o, int members) : members_(members), p_(o, "world", true, this) {}

  void on_data_available(fdds::DataReader* reader) override {
    vigil_idl::StepDone d;
    fdds::SampleInfo info;
    bool complete = false;
    while (reader->take_next_sample(&d, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      if (d.step() == step_ && ++done_ == members_) complete = true;
    }
    if (complete) cv_.notify_one();
  }

  /// Waits until every member's writer and reader matched ours (false after 60 s, saying how
  /// many did).
  bool Matched() {
    fdds::PublicationMatchedStatus pub;
    fdds::SubscriptionMatchedStatus sub;
    for (int i = 0; i < 600; ++i) {
      p_.writer->get_publication_matched_status(pub);
      p_.reader->get_subscription_matched_status(sub);
      if (pub.current_count == members_ && sub.current_count == members_) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::fprintf(stderr, "matched %d Clock readers and %d StepDone writers of %d members\n",
                 pub.current_count, sub.current_count, members_);
    return false;
  }

  /// One lock-step: Clock{step}, then every member's StepDone{step}.
  void Step(std::uint64_t step, bool final) {
    {
      std::lock_guard lock(mutex_);
      step_ = step;
      done_ = 0;
    }
    vigil_idl::Clock c;
    c.step(step);
    c.final(final);
    c.stamp().step(step);
    c.stamp().source("world");
    c.stamp().seq(step + 1);
    p_.writer->write(&c);
    if (final) return;
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return done_ == members_; });
  }

 private:
  int members_;
  Participant p_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t step_ = 0;
  int done_ = 0;
};

/// CPU ticks (utime + stime) and context switches of a process and all its threads.
struct ProcessCost {
  double cpu_seconds = 0;
  std::uint64_t switches = 0;
};

/// A /proc file's text (one read: they are small).
std::string ReadProc(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return "";
  char buf[4096];
  const ssize_t n = read(fd, buf, sizeof buf);
  close(fd);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
}

ProcessCost CostOf(pid_t pid) {
  ProcessCost u;
  const std::string dir = "/proc/" + std::to_string(pid);
  const std::string text = ReadProc(dir + "/stat");
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) return u;
  std::istringstream rest(text.substr(paren + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  u.cpu_seconds = (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator(dir + "/task", ec)) {
    std::istringstream status(ReadProc((task.path() / "status").string()));
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("voluntary_ctxt_switches:", 0) == 0 ||
          line.rfind("nonvoluntary_ctxt_switches:", 0) == 0)
        u.switches += std::stoull(line.substr(line.find(':') + 1));
    }
  }
  return u;
}

ProcessCost Total(const std::vector<pid_t>& pids) {
  ProcessCost t;
  for (const pid_t p : pids) {
    const ProcessCost u = CostOf(p);
    t.cpu_seconds += u.cpu_seconds;
    t.switches += u.switches;
  }
  return t;
}

/// One size: starts the members, runs warm-up and measured steps, prints the row.
int RunSize(const Options& o, int processes, bool inline_answer) {
  std::vector<pid_t> pids{getpid()};
  for (int i = 1; i < processes; ++i) {
    const std::string name = "member/" + std::to_string(i);
    std::vector<std::string> args{
        "vigil_bench_dds_floor",  "--member",  name,     "--run", o.run, "--domain",
        std::to_string(o.domain), "--profile", o.profile};
    if (inline_answer) args.emplace_back("--inline");
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) {
      std::perror("posix_spawn");
      return 1;
    }
    pids.push_back(pid);
  }
  int rc = 0;
  {
    World world(o, processes - 1);
    const auto t0 = std::chrono::steady_clock::now();
    if (!world.Matched()) {
      std::fprintf(stderr, "%d processes: not every member matched within 60 s\n", processes);
      rc = 1;
    } else {
      const double start_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::uint64_t warm = o.steps / 10;
      for (std::uint64_t k = 0; k < warm; ++k) world.Step(k, false);
      const ProcessCost before = Total(pids);
      const auto t1 = std::chrono::steady_clock::now();
      for (std::uint64_t k = warm; k < warm + o.steps; ++k) world.Step(k, false);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      const ProcessCost after = Total(pids);
      const double steps = static_cast<double>(o.steps);
      std::printf("| %d | %s | %.1f | %.3f | %.1f | %.1f |\n", processes,
                  inline_answer ? "listener" : "own thread", steps / wall,
                  1e3 * (after.cpu_seconds - before.cpu_seconds) / steps,
                  static_cast<double>(after.switches - before.switches) / steps, start_s);
      std::fflush(stdout);
      world.Step(warm + o.steps, true);
    }
    // The members leave before the world does (a member that did not match is killed).
    for (std::size_t i = 1; i < pids.size(); ++i) {
      int status = 0;
      for (int t = 0; t < 100 && waitpid(pids[i], &status, WNOHANG) == 0; ++t)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (waitpid(pids[i], &status, WNOHANG) == 0) {
        kill(pids[i], SIGKILL);
        waitpid(pids[i], &status, 0);
      }
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "%d processes: member/%zu ended badly (status %d)\n", processes, i,
                     status);
        rc = 1;
      }
    }
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  if (!o.member.empty()) {
    Member m(o);
    return m.Run();
  }
  std::printf(
      "Fast DDS lock-step floor: Clock and StepDone only, the set's profile (%s), %llu "
      "steps each\n\n",
      o.profile.c_str(), static_cast<unsigned long long>(o.steps));
  std::printf(
      "| processes | member answers from | steps/s | CPU ms/step | switches/step | "
      "match s |\n|---|---|---|---|---|---|\n");
  int rc = 0;
  for (const int n : o.processes)
    for (const bool inline_answer : {false, true}) rc |= RunSize(o, n, inline_answer);
  return rc;
}
