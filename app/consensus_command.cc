// `heed consensus`: several recognised demonstrations of one task aligned
// and voted into one script, each step with its agreement (docs/consensus.md).

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/command_list.h"
#include "app/option_values.h"
#include "engine/consensus/consensus.h"
#include "engine/consensus/consensus_json.h"
#include "engine/consensus/demonstration_reader.h"
#include "engine/core/atomic_file.h"

namespace heed::app {
namespace {

void PrintConsensusHelp() {
  std::printf(
      "usage: heed consensus RECOGNITION RECOGNITION... [--json OUT] [--text OUT]\n\n"
      "Combines two or more demonstrations of one task into one script. Each\n"
      "RECOGNITION is the JSON `heed recognize --json` wrote, a review folder of the\n"
      "teaching station (the task as the teacher left it) or a session folder (its\n"
      "recognition with the teacher's edits). Their action sequences are aligned (a\n"
      "multiple alignment whose costs know the primitives: the same move of another\n"
      "block, a place beside another reference, a step one demonstration lacks) and\n"
      "every step is voted on: a step is in the script when more than half the\n"
      "demonstrations have it, as the reading most of them agree on; where the vote\n"
      "is split (no majority, 1 against 1) or close (the majority's readings were\n"
      "doubted by their recognisers), a question is asked instead of a silent pick.\n"
      "Registrations by the same vote. Block ids are taken as the same physical\n"
      "blocks in every demonstration; a recognition of another desk's blocks, an\n"
      "empty one, or a file that is not a recognition is refused, naming it.\n\n"
      "Writes {\"format\": \"heed-consensus/1\", \"script\": [...], \"registered\": [...],\n"
      "\"steps\": [{\"action\", \"agreement\": k, \"of\": n, \"sources\": [...], \"others\": [...]}],\n"
      "\"questions\": [...]} (docs/consensus.md); `heed export` makes it a task script\n"
      "whose steps carry their agreement.\n\n"
      "options:\n"
      "  --json OUT   the consensus as JSON\n"
      "  --text OUT   the consensus for a person: each step with its agreement and the\n"
      "               other readings, the questions (printed on stdout when neither\n"
      "               --json nor --text is given)\n\n"
      "exit status: 0 written, 1 an input refused or an output not written, 2 usage\n");
}

}  // namespace

int RunConsensus(const std::vector<std::string>& args) {
  std::vector<std::string> inputs;
  std::string json_path, text_path;
  for (ArgumentCursor in(args); in.Next();) {
    const std::string& a = in.arg();
    if (a == "--help" || a == "-h") {
      PrintConsensusHelp();
      return 0;
    } else if (a == "--json") {
      json_path = in.Value();
    } else if (a == "--text") {
      text_path = in.Value();
    } else if (a.rfind("--", 0) == 0) {
      return UnknownOption("consensus", a);
    } else {
      inputs.push_back(a);
    }
  }
  if (inputs.size() < 2) {
    std::fprintf(stderr,
                 "heed consensus: needs two or more RECOGNITIONs of the same task, got %zu (see --help)\n",
                 inputs.size());
    return 2;
  }
  for (size_t i = 0; i < inputs.size(); ++i) {
    for (size_t k = 0; k < i; ++k) {
      if (inputs[k] == inputs[i]) {
        std::fprintf(stderr, "heed consensus: %s: given twice (one demonstration would vote twice)\n",
                     inputs[i].c_str());
        return 2;
      }
    }
  }
  std::vector<Demonstration> demonstrations(inputs.size());
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (Status s = ReadDemonstration(inputs[i], &demonstrations[i]); !s.ok()) {
      std::fprintf(stderr, "heed consensus: %s\n", s.message().c_str());
      return 1;
    }
  }
  Consensus consensus;
  if (Status s = BuildConsensus(demonstrations, ConsensusOptions{}, &consensus); !s.ok()) {
    std::fprintf(stderr, "heed consensus: %s\n", s.message().c_str());
    return 1;
  }
  const std::string text = ConsensusToText(consensus);
  for (const auto& [path, contents] :
       {std::pair<std::string, std::string>{json_path, ConsensusToJson(consensus)},
        std::pair<std::string, std::string>{text_path, text}}) {
    if (path.empty()) continue;
    if (Status s = WriteFileAtomically(path, contents); !s.ok()) {
      std::fprintf(stderr, "heed consensus: %s\n", s.message().c_str());
      return 1;
    }
  }
  if (json_path.empty() && text_path.empty()) std::fputs(text.c_str(), stdout);
  int weakest = consensus.steps.empty() ? 0 : consensus.steps[0].of;
  for (const ConsensusStep& s : consensus.steps) weakest = std::min(weakest, s.agreement);
  std::fprintf(
      stderr, "heed consensus: %zu step(s) from %zu demonstrations, the weakest %d of %zu; %zu question(s)\n",
      consensus.steps.size(), demonstrations.size(), weakest, demonstrations.size(),
      consensus.questions.size());
  return 0;
}

}  // namespace heed::app
