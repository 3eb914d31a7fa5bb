// Hostile inputs (issue 11): each one must end, quickly, in a clear message and its documented exit
// code, never a crash, a hang or a silent acceptance (hostile_support.hpp runs them). Here: the command
// line's counts, shards and outputs, --set paths, numbers and sizes, includes, duplicate keys and study
// files; also the exit-code table of docs/exit-codes.md, one command per code. More corpora:
// test_hostile_configs.cpp (every section and variant) and test_hostile_commands.cpp (every subcommand).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "hostile_support.hpp"
#include "towsim/io/output_lock.hpp"

namespace fs = std::filesystem;

namespace {

using Result = towsim::test::CliResult;
using towsim::test::check_clear;
using towsim::test::TempDir;
const auto sh = [](const std::string& args, int seconds = 30) { return towsim::test::towsim_cli(args, seconds); };

const std::string kCfg = std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml";

std::string study_text(const std::string& body, const std::string& head = "name: t\n") {
  return head + "base: " + kCfg + "\nset: {simulation.duration_s: 10}\n" + body;
}
// The same with the fixed-step RK4, for studies whose factor is its step.
std::string rk4_study_text(const std::string& body) {
  return "name: t\nbase: " + kCfg + "\nset: {simulation.duration_s: 10, simulation.integrator: rk4}\n" + body;
}
const std::string kList = "design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10]}\n";

}  // namespace

TEST_CASE("hostile inputs end in a clear message and a documented exit code", "[cli][hostile]") {
  TempDir d("corpus");
  const std::string study = d.file("s.yaml", study_text(kList));
  fs::create_directories(d.path / "adir");
  fs::create_directories(d.path / "results");
  const std::vector<towsim::test::HostileCase> corpus = {
      // Command line
      {"", 2, "A subcommand is required"},
      {"frobnicate", 2, "error: 'frobnicate' is not a towsim command (the commands: run, trim, check,"},
      {"frobnicate --help", 2, "'frobnicate' is not a towsim command"},
      {"--version extra", 2, "--version takes nothing else"},
      {"check " + study + " --version", 2, "--version takes nothing else"},
      {"check", 2, "config is required"},
      {"check /nonexistent.yaml", 2, "File does not exist"},
      {"study " + study + " -j -1", 2, "wants a whole number from 0 to 1024, got '-1'"},
      {"study " + study + " -j 99999", 2, "wants a whole number from 0 to 1024"},
      {"study " + study + " -j two", 2, "wants a whole number"},
      {"study " + study + " -j 1.5", 2, "wants a whole number"},
      {"study " + study + " --shard 1/2/3", 2, "--shard wants K/N"},
      {"study " + study + " --shard 3/2", 2, "--shard wants K/N"},
      {"study " + study + " --shard 0/2", 2, "--shard wants K/N"},
      {"study " + study + " --shard 1/", 2, "--shard wants K/N"},
      {"study " + study + " --shard ' 1/2'", 2, "--shard wants K/N"},
      {"study " + study + " --shard 1/99999999999", 2, "--shard wants K/N"},
      {"study " + study + " -o ''", 2, "the output file name is empty"},
      {"study " + study + " -o " + (d / "adir"), 2, "is a directory"},
      {"run " + kCfg + " -o ''", 2, "the output file name is empty"},
      {"run " + kCfg + " -o " + (d / "adir") + "/", 2, "is a directory"},
      {"merge '' " + study, 2, "the output file name is empty"},
      {"sobol " + study + " --z depth_level --bootstrap -1", 2, "wants a whole number from 0 to 100000, got '-1'"},
      {"sobol " + study + " --z depth_level --bootstrap 1e9", 2, "wants a whole number"},
      {"table " + study + " --stats --exceed depth_level=abc", 2, "--exceed wants QUANTITY=VALUE"},
      {"table " + study + " --stats --exceed depth_level", 2, "--exceed wants QUANTITY=VALUE"},
      {"table " + study + " --stats --exceed =3", 2, "--exceed wants QUANTITY=VALUE"},
      {"table " + study + " --stats --exceed depth_level=1e999", 2, "--exceed wants QUANTITY=VALUE"},
      {"table " + study + " --exceed depth_level=3", 2, "--exceed needs --stats"},
      // --set paths
      {"check " + kCfg + " --set cable.links.=5", 2, "empty part in the key path"},
      {"check " + kCfg + " --set .cable.links=5", 2, "empty part in the key path"},
      {"check " + kCfg + " --set cable..links=5", 2, "empty part in the key path"},
      {"check " + kCfg + " --set =5", 2, "expected key.path=value"},
      {"check " + kCfg + " --set cable.links", 2, "expected key.path=value"},
      {"check " + kCfg + " --set 'cable.li nks=5'", 2, "may hold only letters"},
      {"check " + kCfg + " --set cable.diameter_m.x=1", 2, "'cable.diameter_m' is a value ('0.0173'), not a mapping"},
      {"check " + kCfg + " --set cable.diameter_m.0=1", 2, "is a value"},
      {"check " + kCfg + " --set cable.99999999999999999999=1", 2, "unknown key"},
      {"check " + kCfg + " --set 'cable.links={a: 1, a: 2}'", 2, "duplicate key"},
      {"check " + kCfg + " --set 'cable.links=[1, 2'", 2, "YAML syntax error"},
      {"check " + kCfg + " --set cable.links=-5", 2, "cable.links"},
      {"check " + kCfg + " --set towfish.fins.-1.name=x", 2,
       "--set: key 'towfish.fins.-1.name' = 'x': 'towfish.fins' is a list of 4; index it with 0 to 3, not '-1'"},
      {"check " + kCfg + " --set towfish.fins.4.name=x", 2, "index it with 0 to 3, not '4'"},
      {"check " + kCfg + " --set towfish.fins.stbd.name=x", 2, "index it with 0 to 3, not 'stbd'"},
      {"check " + kCfg + " --set towfish.fins.99999999999999999999.name=x", 2, "index it with 0 to 3"},
      {"check " + kCfg + " --set 'towfish.fins=[]' --set towfish.fins.0.name=x", 2, "'towfish.fins' is an empty list"},
      {"check " + kCfg + " --set cable.links=1e99", 2, "must be an integer"},
      // A part of a configuration (54 and 29 errors, one per missing key, before): one error.
      {"check " + std::string(TOWSIM_CONFIG_DIR) + "/calibration/trials-1998.yaml", 2,
       "1 configuration error:\n  " + std::string(TOWSIM_CONFIG_DIR) + "/calibration/trials-1998.yaml: key 'simulation': "
       "required key is missing (a mapping, here or in a file included): the file reads as a part of a configuration"},
      {"run " + std::string(TOWSIM_CONFIG_DIR) + "/vehicles/aurora.yaml", 2, "1 configuration error:\n"},
      // Numbers and sizes
      {"check " + kCfg + " --set simulation.integrator=rk4 --set simulation.step_s=1e-310", 7, "integration steps"},
      {"check " + kCfg + " --set simulation.integrator=rk4 --set simulation.step_s=1e400", 2, "too large for a number"},
      {"check " + kCfg + " --set simulation.integrator=rk4 --set simulation.step_s=nan", 2, "simulation.step_s"},
      {"check " + kCfg + " --set simulation.integrator=rk4 --set simulation.step_s=inf", 2, "simulation.step_s"},
      {"check " + kCfg + " --set simulation.integrator=rk4 --set simulation.step_s=0x10", 2, "must be a decimal number"},
      {"check " + kCfg + " --set simulation.duration_s=1e9 --set simulation.integrator=rk4 --set simulation.step_s=1e-6", 7, "integration steps"},
      {"run " + kCfg + " --set simulation.duration_s=1e9 --set simulation.integrator=rk4 --set simulation.step_s=1e-6 -o " + (d / "r.h5"), 7,
       "--allow-large"},
      {"check " + kCfg + " --set output.rate_hz=1e9", 7, "output.rate_hz"},
      {"check " + kCfg + " --set output.shape_interval_s=1e-7", 7, "shape snapshots"},
      {"check " + kCfg + " --set output.rate_hz=0", 2, "output.rate_hz"},
      {"check " + kCfg + " --set output.rate_hz=-3", 2, "output.rate_hz"},
      {"check " + kCfg + " --set simulation.duration_s=1e308", 7, "integration steps"},
  };
  towsim::test::expect_all(corpus);
}

TEST_CASE("hostile files: includes, duplicate keys, sizes, names", "[cli][hostile][config]") {
  TempDir d("files");
  const std::string inc = d.file("inc.yaml", "towfish: {mass_kg: 530}\n");
  struct Case {
    std::string name, text;
    int code;
    std::string message;
  };
  const std::string big(5 * 1024 * 1024, '#');
  const std::vector<Case> corpus = {
      {"zero.yaml", "include: /dev/zero\n", 2, "'/dev/zero': not a regular file"},
      {"dir.yaml", "include: " + d.path.string() + "\n", 2, "not a regular file"},
      {"missing.yaml", "include: nowhere.yaml\n", 2, "cannot open the configuration file (not found)"},
      // A cycle of includes is named as one (it was reported as nesting deeper than 16).
      {"self.yaml", "include: self.yaml\n", 2, "self.yaml:1: key 'include' = 'self.yaml': includes itself ("},
      {"ping.yaml", "include: pong.yaml\n", 2, "pong.yaml:1: key 'include' = 'ping.yaml': closes a cycle of includes ("},
      {"sectioncycle.yaml", "include: " + kCfg + "\ntowfish: {include: ./sectioncycle.yaml}\n", 2,
       "key 'towfish.include' = './sectioncycle.yaml': includes itself ("},
      {"deep0.yaml", "include: deep1.yaml\n", 2, "key 'include' = 'deep17.yaml': includes nest deeper than 16 files"},
      {"loop.yaml", "include: selflink.yaml\n", 2, "selflink.yaml': cannot open the configuration file (Too many levels of symbolic links)"},
      {"dotdot.yaml", "include: lnk/../x.yaml\nsimulation: {duration_s: 1}\n", 2, "lnk/../x.yaml:1: key 'scalar' = '1': unknown key"},
      // A whole configuration whose `simulation` is misspelt is not taken for a part of one: its typo is named.
      {"simtypo.yaml", "simulaton: {duration_s: 1}\ncable: {length_m: 10}\n", 2,
       "simtypo.yaml:1: key 'simulaton' = '(mapping)': unknown key (not used by towsim; check its spelling: did you mean 'simulation'?)"},
      {"dup.yaml", "include: " + kCfg + "\ncable: {links: 10}\ncable: {links: 20}\n", 2,
       "dup.yaml:3: key 'cable': duplicate key (first given at line 2)"},
      {"dupdeep.yaml", "include: " + kCfg + "\ntowfish:\n  mass_kg: 500\n  mass_kg: 510\n", 2,
       "dupdeep.yaml:4: key 'towfish.mass_kg': duplicate key (first given at line 3)"},
      {"dupinc.yaml", "include: dupbase.yaml\n", 2, "dupbase.yaml:2: key 'a': duplicate key (first given at line 1)"},
      {"dupseq.yaml", "include: " + kCfg + "\nx:\n  - {a: 1, a: 2}\n", 2, "key 'x.0.a': duplicate key"},
      {"complexkey.yaml", "include: " + kCfg + "\n? [a, b]\n: 1\n", 2, "a key must be plain text"},
      {"big.yaml", big, 2, "configuration files are limited to"},
      {"scalar.yaml", "just text\n", 2, "a configuration must be a mapping"},
      {"tab.yaml", "a:\n\t- 1\n", 2, "YAML syntax error"},
      {"alias.yaml",
       "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
       "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
       "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
       "g: [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\n",
       2, "more than 1000000 values"},
      // An alias inside its own anchor is a cycle: every walk of the node graph overflowed the stack (SIGSEGV).
      {"cycle.yaml", "a: &a [*a]\n", 2, "nests deeper than 64 levels (an alias inside its own anchor, such as a: &a [*a]?)"},
      {"mapcycle.yaml", "include: " + kCfg + "\nx: &x {y: *x}\n", 2, "nests deeper than 64 levels (an alias inside its own anchor"},
      {"baddoc.yaml", "a: [1, 2\n", 2, "YAML syntax error"},
      // A second document was ignored without a word.
      {"twodocs.yaml", "include: " + kCfg + "\n---\ncable: {links: 3}\n", 2,
       "twodocs.yaml:2: key '(document)': a second YAML document ('---'): a file holds one configuration"},
      // yaml-cpp 0.7's LoadAll never returns on a token that no document consumes (found by the fuzzer).
      {"comma.yaml", ",", 2, "comma.yaml:1: key '(document)': YAML syntax error: a ',' or other token"},
      {"tagcomma.yaml", "!!str ,\n", 2, "YAML syntax error: a ',' or other token that belongs inside"},
      {"binary.yaml", std::string("\0\1\2binary\xff\xfe", 11), 2, "a binary file (it holds NUL bytes), not a YAML configuration"},
      {"output.yaml", std::string("\x89HDF\r\n\x1a\n\0\0", 10), 2, "an HDF5 file (a towsim output?), not a YAML configuration"},
      {"empty.yaml", "", 2, "empty.yaml:1: key '(document)': a configuration must be a mapping"},
      {"yaml2.yaml", "%YAML 2.0\n---\ninclude: " + kCfg + "\n", 2, "YAML syntax error: YAML major version too large"},
      {"mergekey.yaml", "include: " + kCfg + "\nbase: &b {links: 3}\ncable:\n  <<: *b\n", 2, "key 'cable.<<' = '(mapping)': unknown key"},
      {"tagged.yaml", "include: " + kCfg + "\ncable: !!binary aGVsbG8=\n", 2, "key 'cable' = 'aGVsbG8=': must be a mapping"},
      {"quotedup.yaml", "include: " + kCfg + "\n\"cable\": {links: 3}\ncable: {links: 3}\n", 2,
       "quotedup.yaml:3: key 'cable': duplicate key (first given at line 2)"},
      {"inclist.yaml", "include: [a.yaml, b.yaml]\n", 2, "inclist.yaml:1: key 'include': must be a file path"},
      {"incnull.yaml", "include:\n", 2, "key 'include': must be a file path"},
      {"incempty.yaml", "include: \"\"\n", 2, "key 'include': must be a file path"},
      {"incscalar.yaml", "include: scalar.yaml\n", 2,
       "incscalar.yaml:1: key 'include' = 'scalar.yaml': an included file must hold a mapping"},
      {"incinlist.yaml", "include: " + kCfg + "\ntowfish:\n  fins:\n    - {include: f.yaml}\n", 2,
       "key 'towfish.fins.0.include' = 'f.yaml': unknown key"},
  };
  d.file("scalar.yaml", "just text\n");
  d.file("dupbase.yaml", "a: 1\na: 2\n");
  d.file("pong.yaml", "include: ping.yaml\n");
  // A symbolic link to itself was "not found"; a link to a folder followed by '..' was read as the lexically
  // normalised name, another file than the system opens.
  fs::create_symlink("selflink.yaml", d.path / "selflink.yaml");
  fs::create_directories(d.path / "far" / "deep");
  d.file("far/x.yaml", "scalar: 1\n");
  fs::create_symlink(d.path / "far" / "deep", d.path / "lnk");
  for (int i = 1; i < 20; ++i) d.file("deep" + std::to_string(i) + ".yaml", "include: deep" + std::to_string(i + 1) + ".yaml\n");
  for (const Case& c : corpus) {
    INFO(c.name);
    const Result r = sh("check " + d.file(c.name, c.text));
    INFO(r.out.substr(0, 2000));
    CHECK(r.code == c.code);
    CHECK_THAT(r.out, Catch::Contains(c.message));
    check_clear(r.out);
  }
  // The same rules for a study file and its base.
  const std::vector<Case> studies = {
      {"sdup.yaml", study_text(kList + "seed: 1\nseed: 2\n"), 2, "key 'seed': duplicate key"},
      {"sname.yaml", study_text(kList, "name: ../../../escape\n"), 2, "must be a plain file name"},
      {"sname2.yaml", study_text(kList, "name: /tmp/abs\n"), 2, "must be a plain file name"},
      {"sname3.yaml", study_text(kList, "name: .hidden\n"), 2, "must be a plain file name"},
      {"sgrid.yaml",
       study_text("design: grid\nfactors:\n  - {key: a.b, range: {from: 0, to: 1, count: 1000000}}\n"
                  "  - {key: c.d, range: {from: 0, to: 1, count: 1000000}}\n"),
       2, "the design has 1e+12 cases"},
      {"smillion.yaml",
       study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: 500, to: 560, count: 1000}}\n"
                  "  - {key: tow_point.speed_kn, range: {from: 6, to: 10, count: 1000}}\n"),
       7, "1000000 cases (limit 100000)"},
      {"srate.yaml", study_text(kList + "output: {rate_hz: 1e9}\n"), 7, "output.rate_hz"},
      // A rate per case copied its samples onto the study's one time axis by position (case 1's 0 to 105 s
      // labelled 0 to 300 s); a rate in `set` was overridden by the study's own without a word.
      {"sratefactor.yaml",
       study_text("design: list\nfactors:\n  - {key: output.rate_hz, values: [7, 20]}\n"), 2,
       "key 'output.rate_hz' = '(a factor)': a study's histories share one time axis"},
      {"ssamples.yaml",
       study_text("design: monte_carlo\nsamples: 99999999999\nfactors:\n  - {key: a.b, distribution: {type: normal, mean: 0, sd: 1}}\n"),
       2, "samples"},
      {"szero.yaml", "include: /dev/zero\n", 2, "not a regular file"},
      {"s1.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: 0, to: 1, step: 1e-300}}\n"), 2, "gives more than a million levels"},
      {"s2.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: 500, to: 560, step: 0}}\n"), 2, "factors.0.range.step' = '0': must be > 0"},
      {"s3.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: 560, to: 500, step: 5}}\n"), 2, "must be >= from"},
      {"s4.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: 500, to: 560, count: 99999999}}\n"), 2, "must be in [2, 1000000]"},
      {"s5.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, range: {from: .nan, to: 1, count: 3}}\n"), 2, "must be a number"},
      {"s6.yaml", study_text("design: grid\nfactors:\n  - {key: towfish.mass_kg, values: []}\n"), 2, "must be a list of at least 1 numbers"},
      {"s7.yaml", study_text("design: grid\nfactors: 3\n"), 2, "must be a non-empty list of mappings"},
      {"s8.yaml", study_text("design: grid\nfactors:\n  - {key: \"\", values: [1]}\n"), 2, "must be a configuration key path"},
      {"s9.yaml", study_text("design: grid\nfactors:\n  - {key: a..b, values: [1]}\n"), 2, "must be a configuration key path"},
      {"s10.yaml", study_text("design: grid\nfactors:\n  - {key: 'a b', values: [1]}\n"), 2, "must be a configuration key path"},
      {"s11.yaml",
       study_text("design: list\nfactors:\n  - {key: towfish.mass_kg, values: [500, 510]}\n  - {key: tow_point.speed_kn, values: [9]}\n"),
       2, "a list design zips levels and needs equal counts"},
      {"s12.yaml", study_text("design: one_at_a_time\nfactors:\n  - {key: towfish.mass_kg, values: [500, 510]}\n"), 2,
       "factors.0.base': required key is missing"},
      {"s13.yaml", study_text("design: monte_carlo\nsamples: -4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: uniform, low: 500, high: 510}}\n"), 2,
       "key 'samples' = '-4': must be in [1, 10000000]"},
      {"s14.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: uniform, low: 500, high: 510}}\nseed: 1e30\n"), 2, "key 'seed' = '1e30': must be an integer"},
      {"s15.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: uniform, low: 510, high: 500}}\n"), 2, "lo must be < hi"},
      {"s16.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: normal, mean: .inf, sd: 1}}\n"), 2, "must be a number"},
      // An unreadable bound is one problem, without a follow-on "lo must be < hi" from its stand-in 0.
      {"s17.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: uniform, low: 5, high: abc}}\n"), 2, "1 configuration error:"},
      {"s18.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: truncated_normal, mean: 1, sd: 1, low: 0}}\n"), 2, "1 configuration error:"},
      {"s17.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: discrete, values: [1, 2], weights: [0, 0]}}\n"), 2, "weights must have a positive finite sum"},
      {"s18.yaml", study_text("design: monte_carlo\nsamples: 4\nfactors:\n  - {key: towfish.mass_kg, distribution: {type: truncated_normal, mean: 0, sd: 1, low: 50, high: 60}}\n"), 2, "check the bounds and units"},
      {"s19.yaml", study_text(kList + "output: {histories: yes}\n"), 2, "must be true or false"},
      {"s20.yaml", study_text(kList + "output: {rate_hz: 0}\n"), 2, "output.rate_hz' = '0': must be > 0"},
      {"s21.yaml", study_text(kList + "design: grid\n"), 2, "key 'design': duplicate key (first given at line 4)"},
      {"s22.yaml", "name: t\nbase: /dev/null\n" + kList, 2, "'/dev/null': not a regular file"},
      // Found by the fuzzer (fuzz/): a `set` list instead of a mapping escaped as a yaml-cpp exception.
      {"s23.yaml", "name: t\nbase: " + kCfg + "\nset:\n  - {key: a, values: [1]}\n" + kList, 2,
       "key 'set' = '(sequence)': must be a mapping"},
      // A key varied twice: a tie on a factor's key, or two ties on one key, failed after every case had run
      // (exit 6, "object already exists"); a `set` key that is also a factor silently lost to the factor.
      {"s24.yaml", study_text(kList + "  - {key: tow_point.speed_kn, tie: {to: tow_point.speed_kn}}\n"), 2,
       "s24.yaml:7: key 'factors.1.key' = 'tow_point.speed_kn': appears twice (factors and ties each vary a key of their own)"},
      {"s25.yaml", study_text(kList + "  - {key: towfish.mass_kg, tie: {to: tow_point.speed_kn, scale: 10}}\n"
                                      "  - {key: towfish.mass_kg, tie: {to: tow_point.speed_kn, scale: 20}}\n"),
       2, "key 'factors.2.key' = 'towfish.mass_kg': appears twice"},
      {"s26.yaml", "name: t\nbase: " + kCfg + "\nset: {simulation.duration_s: 10, tow_point.speed_kn: 5}\n" + kList, 2,
       "key 'set.tow_point.speed_kn' = '5': is also a factor of the study: give it in factors or in set, not both"},
      {"s27.yaml", "name: t\nbase: " + std::string(TOWSIM_CONFIG_DIR) + "\n" + kList, 2, "key 'base' = '" +
       std::string(TOWSIM_CONFIG_DIR) + "': '" + std::string(TOWSIM_CONFIG_DIR) + "': not a regular file"},
      {"s28.yaml", "name: t\nbase: nowhere.yaml\n" + kList, 2, "key 'base' = 'nowhere.yaml': file not found"},
      {"s29.yaml", "name: t\n" + kList, 2, "key 'base': required key is missing"},
      {"s30.yaml", "name: t\nbase: " + kCfg + "\nset: {simulation.duration_s: {a: 1}}\n" + kList, 2,
       "key 'set.simulation.duration_s' = '(mapping)': must be a string"},
      {"s31.yaml", "name: t\nbase: " + kCfg + "\nset: {cable.links: 1.5}\n" + kList, 2, "key 'cable.links' = '1.5': must be an integer"},
      {"s32.yaml", study_text("design: list\nfactors:\n  - {key: towfish.nosuch_kg, values: [9, 10]}\n"), 2,
       "key 'towfish.nosuch_kg' = '9': factor 'towfish.nosuch_kg' at 9: unknown key"},
      {"s33.yaml", study_text("design: list\nfactors:\n  - {key: cable.links, values: [10, 10.5]}\n"), 2,
       "factor 'cable.links' at 10.5: must be an integer"},
      {"s34.yaml", study_text("design: list\nfactors:\n  - {key: towfish.fins.9.name, values: [1]}\n"), 2,
       "'towfish.fins' is a list of 4; index it with 0 to 3, not '9'"},
      {"s35.yaml", study_text("design: list\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10], range: {from: 1, to: 2, count: 2}}\n"),
       2, "key 'factors.0.range' = '(mapping)': unknown key"},
      {"s36.yaml", study_text("design: grid\nfactors:\n  - {key: tow_point.speed_kn, range: {from: 1, to: 2, count: 2, step: 1}}\n"), 2,
       "key 'factors.0.range.step' = '1': give exactly one of step and count"},
      {"s37.yaml", study_text("design: grid\nfactors:\n  - {key: tow_point.speed_kn, distribution: {type: uniform, low: 1, high: 2}}\n"), 2,
       "key 'factors.0.distribution' = '(mapping)': unknown key"},
      {"s38.yaml", study_text("design: monte_carlo\nsamples: 3\nfactors:\n  - {key: tow_point.speed_kn, values: [1, 2]}\n"), 2,
       "key 'factors.0.values' = '(sequence)': unknown key"},
      {"s39.yaml", study_text("design: latin_hypercube\nsamples: 0\nfactors:\n  - {key: tow_point.speed_kn, distribution: {type: uniform, low: 1, high: 2}}\n"),
       2, "key 'samples' = '0': must be in [1, 10000000]"},
      {"s40.yaml", study_text("design: sobol\nsamples: 4\nfactors:\n  - {key: tow_point.speed_kn, distribution: {type: lognormal, median: -1, sigma_log: 1}}\n"),
       2, "key 'factors.0.distribution.median' = '-1': must be > 0"},
      {"s41.yaml", study_text("design: sobol\nsamples: 4\nfactors:\n  - {key: tow_point.speed_kn, distribution: {type: gamma, shape: 2}}\n"),
       2, "key 'factors.0.distribution.type' = 'gamma': must be one of: uniform, normal"},
      {"s42.yaml", study_text(kList + "output: {rate_hz: 2, histories: false, shapes: true}\n"), 2, "key 'output.shapes' = 'true': unknown key"},
      {"s43.yaml", study_text(kList + "factors2: []\n"), 2, "key 'factors2' = '(sequence)': unknown key"},
      {"s44.yaml", study_text(kList, "name: \"a\\nb\"\n"), 2, "must be a plain file name"},
      {"s45.yaml", study_text(kList, "name: " + std::string(201, 'x') + "\n"), 2, "at most 200 characters"},
      {"s46.yaml", study_text(kList, "name: [a]\n"), 2, "key 'name' = '(sequence)': must be a string"},
      {"s47.yaml", study_text("design: one_at_a_time\nfactors:\n  - {key: tow_point.speed_kn, values: [9, 10], base: 1e400}\n"), 2,
       "key 'factors.0.base' = '1e400': is too large for a number"},
      {"s48.yaml", study_text("design: list\nfactors:\n  - key: tow_point.speed_kn\n    values: [9, 10]\n    key: towfish.mass_kg\n"), 2,
       "key 'factors.0.key': duplicate key (first given at line 6)"},
      {"s49.yaml", rk4_study_text("design: list\nfactors:\n  - {key: simulation.step_s, values: [0.05, 1e-9]}\n"), 7,
       "case 1 of the study is too large: 1e+10 integration steps"},
      // Found by the fuzzer: a factor that is a plain value before a mapping escaped as a yaml-cpp
      // "operator[] call on a scalar" (exit 1).
      {"s51.yaml", study_text("design: list\nfactors:\n  - Z\n  - {key: tow_point.speed_kn, values: [9, 10]}\n"), 2,
       "key 'factors.0' = 'Z': must be a mapping"},
      {"s50.yaml", study_text("design: zigzag\nfactors:\n  - {key: tow_point.speed_kn, values: [9]}\n"), 2,
       "key 'design' = 'zigzag': must be one of: list, grid"},
  };
  for (const Case& c : studies) {
    INFO(c.name);
    const Result r = sh("study " + d.file(c.name, c.text) + " -q -o " + (d / "out.h5"));
    INFO(r.out.substr(0, 2000));
    CHECK(r.code == c.code);
    CHECK_THAT(r.out, Catch::Contains(c.message));
    check_clear(r.out);
  }
  CHECK(!fs::exists(d / "out.h5"));
  // A study name cannot place the default output outside results/: nothing appears beside the folder.
  CHECK(!fs::exists(fs::path(TOWSIM_BINARY).parent_path().parent_path() / "escape.h5"));
}

TEST_CASE("every documented exit code is reached", "[cli][exit]") {
  TempDir d("exit");
  std::map<int, Result> seen;
  seen[0] = sh("check " + kCfg);
  seen[1] = sh("table " + d.file("not.h5", "this is not HDF5\n"));
  seen[2] = sh("check " + kCfg + " --set cable.diameter_m=-1");
  seen[3] = sh("run " + kCfg + " --set simulation.duration_s=10 --set simulation.integrator=rk4 --set simulation.step_s=5 -o " + (d / "div.h5"));
  seen[4] = sh("trim " + kCfg + " --set towfish.control.depth_setpoint_m=240");
  const std::string ff = d.file("ff.yaml", rk4_study_text("design: list\nfactors:\n  - {key: simulation.step_s, values: [5.0, 0.05]}\n"));
  seen[5] = sh("study " + ff + " -q -j 1 --fail-fast -o " + (d / "ff.h5"));
  // The failing case last: every case had run when it failed, nothing was stopped, and the whole study file
  // is written; the exit is --fail-on's (a diverged case: 9 with --fail-on diverged, 0 by default), not 5.
  const std::string last = d.file("last.yaml", rk4_study_text("design: list\nfactors:\n  - {key: simulation.step_s, values: [0.05, 5.0]}\n"));
  const auto whole = sh("study " + last + " -q -j 1 --fail-fast --fail-on diverged -o " + (d / "last.h5"));
  CHECK(whole.code == 9);
  CHECK_THAT(whole.out, Catch::Contains("--fail-fast stopped nothing"));
  CHECK(fs::exists(d / "last.h5"));
  CHECK(sh("study " + last + " -q -j 1 --fail-fast -o " + (d / "last2.h5")).code == 0);
  // 6 (a failed write) is reached for real in test_reliability.cpp (RLIMIT_FSIZE); here: an unwritable folder.
  fs::create_directories(d.path / "ro");
  fs::permissions(d.path / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const bool root = geteuid() == 0;  // root writes anyway: use a path below a regular file instead
  seen[6] = sh("run " + kCfg + " --set simulation.duration_s=2 -o " + (root ? d.file("plain", "x") + "/sub/r.h5" : d / "ro/r.h5"));
  seen[7] = sh("check " + kCfg + " --set output.rate_hz=1e9");
  {
    const auto lock = towsim::io::OutputLock::acquire(d / "locked.h5", "exit code test");
    seen[8] = sh("study " + d.file("l.yaml", study_text(kList)) + " -q -o " + (d / "locked.h5"));
    // A run into an output that a study holds (before, the run wrote it and the study later replaced it).
    const auto run = sh("run " + kCfg + " --set simulation.duration_s=1 -o " + (d / "locked.h5"));
    CHECK(run.code == 8);
    CHECK_THAT(run.out, Catch::Contains("in use by another towsim (") && Catch::Contains("exit code test"));
    CHECK(!fs::exists(d / "locked.h5"));
  }
  const std::string errs = d.file("e.yaml", study_text("design: list\nfactors:\n  - {key: towfish.control.depth_setpoint_m, "
                                                        "values: [80, 400]}\n"));
  seen[9] = sh("study " + errs + " -q --fail-on infeasible -o " + (d / "e.h5"));
  const std::map<int, std::string> message = {
      {0, "ok"}, {1, "error: "}, {2, "must be > 0"}, {3, "diverged"}, {4, "cannot be reached"},
      {5, "--fail-fast"}, {6, "error: output not written"}, {7, "refused: "}, {8, "in use by another towsim"},
      {9, "1 of 2 cases failed: 1 infeasible"}};
  for (const auto& [code, r] : seen) {
    INFO("exit code " << code << ": " << r.out);
    CHECK(r.code == code);
    CHECK_THAT(r.out, Catch::Contains(message.at(code)));
    check_clear(r.out);
  }
  fs::permissions(d.path / "ro", fs::perms::owner_all);
}
