// Streaming campaigns (docs/MONTE_CARLO.md): rows in index order for any
// thread count, shard and resume point; the stop token; statistics computed
// from samples.csv one column at a time equal the in-memory reduction bit for
// bit; statistics with fewer than 2 completed runs; the capped failure list;
// the samples.csv reader's checks; the campaign section's messages. Short
// samples (0.05 s simulated), a few seconds in all.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "biped/campaign/campaign.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::campaign;

namespace {

// A normal draw of std 1 around 1 makes some mass factors negative: those
// samples are "invalid" (every controller failed, NaN metrics), the rest run.
const char* kMixed = R"(
name: stream_test
campaign: {runs: 24, seed: 9}
uncertainty:
  mass_factor: [{normal: {mean: 1, std: 1}}, 2, 1, 2, {uniform: [1.5, 2.5]}]
  torso_mass_amplitude: {uniform: [0, 0.4]}
sim: {duration_s: 0.05}
)";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("biped_test_stream_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Collected {
  std::vector<SampleRow> rows;
  CampaignRun run;
};

Collected collect(const Campaign& c, RunOptions o) {
  Collected out;
  o.on_row = [&](const SampleRow& r) { out.rows.push_back(r); };
  out.run = run_campaign(c, o);
  return out;
}

std::string stats_of_file(const fs::path& dir, const Campaign& c, const std::vector<SampleRow>& rows) {
  const fs::path f = dir / "samples.csv";
  std::ofstream(f) << samples_csv(value_paths(c), c.controllers, rows);
  return summary_statistics_csv(f).dump();
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(CampaignStream, RowsInIndexOrderForAnyThreadsShardAndSkip) {
  const Campaign c = campaign_from_yaml(YAML::Load(kMixed), "t.yaml");
  RunOptions o;
  o.threads = 1;
  const Collected one = collect(c, o);
  ASSERT_EQ(one.rows.size(), 24u);
  for (unsigned threads : {2u, 3u}) {
    RunOptions p;
    p.threads = threads;
    p.shard = {1, 3};
    p.skip = 2;  // a resumed shard: positions 2.. of 1, 4, 7, ...
    const Collected r = collect(c, p);
    EXPECT_EQ(r.run.total, 8u);
    EXPECT_EQ(r.run.done, 8u);
    ASSERT_EQ(r.rows.size(), 6u);
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      EXPECT_EQ(r.rows[k].index, 1 + 3 * (k + 2));
      EXPECT_EQ(samples_csv_row(r.rows[k]), samples_csv_row(one.rows[r.rows[k].index]));
    }
  }
}

TEST(CampaignStream, StopTokenEndsAtASampleBoundaryWithAPrefix) {
  Campaign c = campaign_from_yaml(YAML::Load(kMixed), "t.yaml");
  // No index list is allocated up front: the largest campaign starts at once.
  c.runs = kMaxRuns;
  std::atomic<bool> stop{false};
  RunOptions o;
  o.threads = 2;
  o.stop = &stop;
  std::vector<std::uint64_t> seen;
  o.on_row = [&](const SampleRow& r) {
    seen.push_back(r.index);
    if (seen.size() == 5) stop = true;
  };
  const CampaignRun run = run_campaign(c, o);
  EXPECT_TRUE(run.interrupted());
  EXPECT_EQ(run.total, kMaxRuns);
  EXPECT_GE(run.done, 5u);
  // Rows finished out of order (waiting in the reorder buffer) and the samples in
  // progress on the 2 threads are delivered too; nothing new starts.
  EXPECT_LE(run.done, 5u + kReorderWindow + 2u);
  ASSERT_EQ(seen.size(), run.done);
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], k);
}

TEST(CampaignStream, SinkErrorStopsTheCampaignAndIsRethrown) {
  const Campaign c = campaign_from_yaml(YAML::Load(kMixed), "t.yaml");
  RunOptions o;
  o.threads = 2;
  int calls = 0;
  o.on_row = [&](const SampleRow&) {
    if (++calls == 3) throw std::runtime_error("disk full");
  };
  EXPECT_EQ(message_of([&] { run_campaign(c, o); }), "disk full");
  EXPECT_EQ(calls, 3);  // no row after the failing one
}

TEST(CampaignStream, FileStatisticsEqualInMemoryBitForBit) {
  const Campaign c = campaign_from_yaml(YAML::Load(kMixed), "t.yaml");
  RunOptions o;
  o.threads = 2;
  const Collected r = collect(c, o);
  const auto mem = summary_statistics(c.controllers, r.rows);
  const auto& ctc = mem["controllers"]["ctc"];
  ASSERT_GT(ctc["failures"].get<int>(), 0) << "the campaign must mix failed and completed runs";
  ASSERT_GT(ctc["completed"].get<int>(), 2);
  const fs::path d = temp_dir("equal");
  EXPECT_EQ(stats_of_file(d, c, r.rows), mem.dump());
  fs::remove_all(d);
}

TEST(CampaignStream, FewerThanTwoCompletedRunsHaveNoSpread) {
  const Campaign c = campaign_from_yaml(YAML::Load(kMixed), "t.yaml");
  RunOptions o;
  o.runs = 1;
  const Collected r = collect(c, o);
  ASSERT_EQ(r.rows.size(), 1u);
  const auto one = summary_statistics(c.controllers, r.rows);
  const auto& m = one["controllers"]["ctc"]["metrics"]["max_abs_error[0]"];
  if (one["controllers"]["ctc"]["completed"] == 1) {
    EXPECT_TRUE(m["mean"].is_number());
    EXPECT_TRUE(m["p50"].is_number());
  }
  EXPECT_TRUE(m["std"].is_null());
  EXPECT_TRUE(m["ci95"].is_null());
  const std::string table = statistics_table_text(one);
  EXPECT_NE(table.find("std and the 95% interval need at least 2"), std::string::npos) << table;
  EXPECT_EQ(table.find("nan"), std::string::npos) << table;

  // No completed run: every statistic null, the table says "-".
  SampleRow failed = r.rows[0];
  for (auto& cr : failed.controllers) cr.status = "invalid", cr.contact_valid = false;
  const auto none = summary_statistics(c.controllers, {failed});
  for (const char* k : {"mean", "std", "p5", "p50", "p95", "ci95"})
    EXPECT_TRUE(none["controllers"]["smc"]["metrics"]["rms_error[1]"][k].is_null()) << k;
  EXPECT_EQ(statistics_table_text(none).find("nan"), std::string::npos);
  EXPECT_EQ(statistics_table_text(summary_statistics(c.controllers, {})), "no samples: no statistics\n");
}

TEST(CampaignStream, FailureListIsCappedButEveryFailureCounted) {
  SampleRow row;
  row.controllers.resize(1);
  row.controllers[0].status = "fell";
  row.controllers[0].reason = "hip below ground";
  row.controllers[0].metrics.assign(metric_names().size(), 0.0);
  std::vector<SampleRow> rows;
  for (std::uint64_t k = 0; k < kFailedListed + 50; ++k) {
    row.index = k;
    rows.push_back(row);
  }
  const auto s = summary_statistics({"ctc"}, rows);
  const auto& e = s["controllers"]["ctc"];
  EXPECT_EQ(e["failures"], kFailedListed + 50);
  EXPECT_EQ(e["failed"].size(), kFailedListed);
  EXPECT_EQ(e["failed_not_listed"], 50);
  EXPECT_EQ(e["failed"].back()["index"], kFailedListed - 1);
  // The file path streams the same capped list.
  const fs::path d = temp_dir("cap");
  std::ofstream(d / "samples.csv") << samples_csv({}, {"ctc"}, rows);
  EXPECT_EQ(summary_statistics_csv(d / "samples.csv").dump(), s.dump());
  fs::remove_all(d);
}

TEST(CampaignStream, ReaderNamesFileLineAndColumn) {
  const fs::path d = temp_dir("reader");
  SampleRow row;
  row.index = 3;
  row.values = {1.5};
  row.controllers.resize(1);
  row.controllers[0].status = "completed";
  row.controllers[0].metrics.assign(metric_names().size(), 0.25);
  row.controllers[0].contact_valid = true;
  const std::string header = samples_csv_header({"a.b"}, {"ctc"});
  const std::string good = samples_csv_row(row);
  auto read_all = [&](const std::string& text, bool tolerate = false) {
    std::ofstream(d / "s.csv", std::ios::binary) << text;
    return message_of([&] {
      SamplesReader in(d / "s.csv", tolerate);
      for (SampleRow r; in.next(r);) {
      }
    });
  };
  const std::string file = (d / "s.csv").string();
  EXPECT_EQ(read_all(header + good + good), "(no exception)");
  auto with_field = [&](std::size_t field, const std::string& v) {
    std::string line = good;
    std::size_t at = 0;
    for (std::size_t k = 0; k < field; ++k) at = line.find(',', at) + 1;
    const std::size_t end = std::min(line.find(',', at), line.size() - 1);
    return line.replace(at, end - at, v);
  };
  // Column 4 is ctc.max_abs_error[0] (index, a.b, ctc.status, ...).
  EXPECT_EQ(
      read_all(header + good + with_field(3, "nan")),
      file + ":3: column 4 ('ctc.max_abs_error[0]'): a completed run's metric must be a finite number, got 'nan'");
  EXPECT_EQ(read_all(header + with_field(3, "1e999")),
            file + ":2: column 4 ('ctc.max_abs_error[0]'): out of the range of a double: '1e999'");
  EXPECT_EQ(read_all(header + with_field(0, "12x")),
            file + ":2: column 1 ('index'): not a sample index (an integer in 0..2^64-1): '12x'");
  EXPECT_EQ(read_all(header + with_field(0, "99999999999999999999")),
            file + ":2: column 1 ('index'): not a sample index (an integer in 0..2^64-1): '99999999999999999999'");
  EXPECT_EQ(read_all(header + with_field(1, "inf")),
            file + ":2: column 2 ('a.b'): a sampled value must be a finite number, got 'inf'");
  EXPECT_EQ(read_all(header + with_field(1, " 2")), file + ":2: column 2 ('a.b'): not a number: ' 2'");
  // The contact column follows the metrics: index, a.b, ctc.status, then the metrics.
  const std::size_t contact = 3 + metric_names().size();
  EXPECT_EQ(read_all(header + with_field(contact, "2")),
            file + ":2: column " + std::to_string(contact + 1) + " ('ctc.contact_valid'): must be 0 or 1, got '2'");
  // A failed run's metrics are NaN by design, and not an error.
  EXPECT_EQ(read_all(header + with_field(3, "nan").replace(good.find("completed"), 9, "fell")), "(no exception)");
  // A cut last line: an error for a finished file, dropped for a resumed one.
  const std::string cut = header + good + good.substr(0, 20);
  EXPECT_EQ(read_all(cut), file + ":3: the last line has no newline: the file was cut short");
  EXPECT_EQ(read_all(cut, true), "(no exception)");
  SamplesReader in(d / "s.csv", true);
  SampleRow r;
  EXPECT_TRUE(in.next(r));
  EXPECT_FALSE(in.next(r));
  EXPECT_EQ(in.complete_bytes(), header.size() + good.size());
  fs::remove_all(d);
}

// Only regular files, and no line longer than a biped-written one: a directory,
// a pipe or a gigabyte without a newline is refused instead of read into memory.
TEST(CampaignStream, ReaderIsBoundedAndReadsOnlyFiles) {
  const fs::path d = temp_dir("reader_bounds");
  EXPECT_EQ(message_of([&] { SamplesReader in(d); }), d.string() + ": is a directory, not a file");
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(message_of([&] { SamplesReader in(d / "fifo"); }),
            (d / "fifo").string() + ": is not a regular file (a device, pipe or socket cannot be an input)");
  std::ofstream(d / "long.csv", std::ios::binary) << samples_csv_header({"a.b"}, {"ctc"}) << std::string(3u << 20, '7');
  EXPECT_EQ(message_of([&] {
              SamplesReader in(d / "long.csv");
              for (SampleRow r; in.next(r);) {
              }
            }),
            (d / "long.csv").string() + ":2: a line of more than 1048576 bytes: not a samples.csv biped wrote");
  fs::remove_all(d);
}

// A campaign file without `name:` is named after its file, or "scenario" when the
// stem is not a valid name (it used to be rejected: "my campaign.yaml").
TEST(CampaignStream, FileWithoutNameAndASpaceInItsNameLoads) {
  const fs::path d = temp_dir("named");
  std::ofstream(d / "my campaign.yaml") << "campaign: {runs: 2, seed: 1}\nsim: {duration_s: 0.05}\n";
  std::ofstream(d / "plain.yaml") << "campaign: {runs: 2, seed: 1}\nsim: {duration_s: 0.05}\n";
  EXPECT_EQ(sample_scenario(load_campaign_file(d / "my campaign.yaml"), 0).name, "scenario");
  EXPECT_EQ(sample_scenario(load_campaign_file(d / "plain.yaml"), 0).name, "plain");
  fs::remove_all(d);
}

TEST(CampaignStream, Sha256AndJsonErrors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')), "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
  const fs::path d = temp_dir("json");
  std::ofstream(d / "s.json") << "{\n  \"campaign\": {\"seed\": 1,\n    \"runs\": x}\n}\n";
  EXPECT_EQ(
      message_of([&] { read_json_file(d / "s.json"); }).rfind((d / "s.json").string() + ":3:13: not valid JSON: ", 0),
      0u)
      << message_of([&] { read_json_file(d / "s.json"); });
  // A number beyond a double is nlohmann's out_of_range, not a parse_error: the same one-line refusal.
  EXPECT_EQ(message_of([&] { parse_json_text(R"({"campaign": {"runs": 1e309}})", "big.json"); }),
            "big.json: not valid JSON: number overflow parsing '1e309'");
  const auto j = nlohmann::ordered_json::parse(R"({"campaign": {"seed": "7", "runs": 3}})");
  EXPECT_EQ(message_of([&] { json_u64(j, "campaign.seed", "f.json"); }),
            "f.json: campaign.seed: must be an unsigned integer, got \"7\"");
  EXPECT_EQ(message_of([&] { json_string(j, "campaign.status", "f.json"); }),
            "f.json: campaign.status: missing (expected a string)");
  EXPECT_EQ(json_u64(j, "campaign.runs", "f.json"), 3u);
  fs::remove_all(d);
}

TEST(CampaignStream, CampaignSectionNamesTheKeyAsWritten) {
  auto problems = [](const std::string& yaml) {
    try {
      campaign_from_yaml(YAML::Load(yaml), "t.yaml");
    } catch (const CampaignError& e) {
      return e.problems();
    }
    return std::vector<std::string>{};
  };
  EXPECT_EQ(problems("campaign: {Runs: 5, seed: 1}\n"),
            std::vector<std::string>{
                "campaign.Runs: unknown key (did you mean 'runs'?) (expected runs, seed, sweep), got 5"});
  EXPECT_EQ(
      problems("campaign: {runs: 5, sed: 1}\n"),
      std::vector<std::string>{"campaign.sed: unknown key (did you mean 'seed'?) (expected runs, seed, sweep), got 1"});
  EXPECT_EQ(problems("campaign: {runs: 5, runs: 6}\n"), std::vector<std::string>{"campaign.runs: duplicate key"});
  EXPECT_EQ(problems("campaign: {runs: 1e9}\n"),
            std::vector<std::string>{"campaign.runs: must be an integer in 1..1000000000 (digits only), got 1e9"});
  EXPECT_EQ(problems("campaign: {runs: 1000000001}\n").size(), 1u);
  EXPECT_TRUE(problems("campaign: {runs: 1000000000}\n").empty());
  EXPECT_EQ(problems("campaign: {runs: 2, [a]: 1}\n"),
            std::vector<std::string>{"campaign.[a]: unknown key (expected runs, seed, sweep), got 1"});
}
