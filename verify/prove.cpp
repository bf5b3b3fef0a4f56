// `enrich prove SCENE... [--claims LIST] [--report FILE] [--digits N] [--threads T]
// [--no-times] [--quiet]`:
// the paper's identities and bounds proved on the whole domain of each scene
// (lib/prove/prove_scene.hpp). Exit 0 when no claim is refuted or unproved
// (n/a is counted in the summary), 1 otherwise, 2 on bad input.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "output/atomic_write.hpp"
#include "prove/cloud_regularity.hpp"
#include "prove/prove_report.hpp"
#include "prove/prove_scene.hpp"
#include "output/version.hpp"
#include "scene/cloud_scene.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace enrich::cli {

Action add_prove(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenes, claims;
    std::string report;
    int digits = 17, threads = 1;
    bool no_times = false, quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("prove", "prove the paper's identities and bounds on the whole domain, exactly");
  sub->add_option("scenes", opt->scenes, "scene files (TOML)")->required();
  sub->add_option("--claims", opt->claims, "claims to prove (default: all)")->delimiter(',');
  sub->add_option("--report", opt->report, "write a JSON report to FILE (atomically)");
  sub->add_option("--digits", opt->digits, "significant digits of printed enclosures (default 17)");
  sub->add_option("--threads", opt->threads, "threads for the pieces of a scene (default 1; results do not depend on it)");
  sub->add_flag("--no-times", opt->no_times, "leave the run times out of the table");
  sub->add_flag("--quiet", opt->quiet, "no progress line per scene on stderr");
  return [opt] {
    const auto& known = prove::known_claims();
    for (const auto& c : opt->claims)
      if (std::find(known.begin(), known.end(), c) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw BadInput("--claims", c, "unknown claim (known: " + list + ")");
      }
    if (opt->threads < 1 || opt->threads > 256)
      throw BadInput("--threads", std::to_string(opt->threads), "must be between 1 and 256");
    if (opt->digits < 1 || opt->digits > 1000)
      throw BadInput("--digits", std::to_string(opt->digits), "must be between 1 and 1000");
    // Every scene is read (and refused) before any is proved. A point cloud
    // has one claim, `regularity`, proved box by box on the particles'
    // bounding box for a tensor-product window and for a radial window that is
    // a polynomial in ‖z‖² (prove/cloud_regularity.hpp).
    SceneOptions read_options;
    read_options.gram_everywhere = false;  // a singular M(x) is what `regularity` refutes
    std::vector<SceneSpec> scenes;
    std::vector<CloudSpec> clouds;
    for (const auto& s : opt->scenes) {
      if (is_cloud_scene(read_scene_text(s), s)) {
        clouds.push_back(read_cloud_scene(s));
        continue;
      }
      scenes.push_back(read_scene(s, read_options));
      require_enriched(scenes.back(), "prove");
      require_one_dilation(scenes.back(), "prove");
    }
    nlohmann::json docs = nlohmann::json::array();
    std::map<std::string, int> counts;
    const bool cloud_claim = opt->claims.empty() || std::find(opt->claims.begin(), opt->claims.end(), "regularity") != opt->claims.end();
    for (const auto& cloud : clouds) {
      if (!cloud_claim) {
        std::cout << "prove " << cloud.path << ": point cloud: regularity not asked (n/a)\n";
        ++counts["n/a"];
        continue;
      }
      const auto r = prove::prove_cloud_regularity(cloud, 8, opt->threads);
      prove::print_cloud_regularity(std::cout, cloud, r, !opt->no_times);
      docs.push_back(prove::cloud_regularity_json(cloud, r, !opt->no_times));
      ++counts[r.status == "not handled" ? "unproved" : r.status];
    }
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      if (!opt->quiet && scenes.size() > 1)
        std::cerr << "prove: scene " << i + 1 << "/" << scenes.size() << " " << scenes[i].path << "\n";
      const prove::SceneProof proof = prove::prove_scene(scenes[i], {opt->claims, Rational(0), Rational(1), opt->threads});
      prove::print_table(std::cout, proof, opt->digits, !opt->no_times);
      docs.push_back(prove::to_json(proof, opt->digits));
      for (const auto& c : proof.claims) ++counts[c.status];
    }
    int total = 0;
    for (const auto& [status, n] : counts) total += n;
    std::cout << "summary: " << scenes.size() + clouds.size() << " scene(s), " << total << " claim(s): " << counts["proved"]
              << " proved, " << counts["refuted"] << " refuted, " << counts["unproved"] << " unproved, "
              << counts["n/a"] << " n/a\n";
    if (!opt->report.empty())
      write_file_atomically(opt->report, nlohmann::json{{"version", version}, {"scenes", docs}}.dump(2) + "\n");
    // n/a is not a pass: the table and the summary name it; like `run`, it does not fail the command.
    return counts["refuted"] + counts["unproved"] == 0 ? exit_ok : exit_check_failed;
  };
}

}  // namespace enrich::cli
