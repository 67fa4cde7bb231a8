// nnetbin/nnet-copy.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <vector>

#include "base/log.h"
#include "nnet/nnet-proto.h"
#include "nnet/nnet-utils.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Copy a network, converting binary/text, removing components from\n"
        "either end, appending the components of another model or of a\n"
        "prototype, and freezing or unfreezing components (applied in that\n"
        "order; indices are 0-based after the removals and appends).\n"
        "\n"
        "Usage: nnet-copy [options] <model-in> <model-out>\n"
        "e.g.: nnet-copy --binary=false --remove-last-components=2 "
        "--freeze-components=2:5 tiny.nnet -\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 remove_first = 0, remove_last = 0;
    uint32 seed = 777;
    std::string append_nnet, append_proto, freeze, unfreeze;
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("remove-first-components", &remove_first,
                "Remove this many components from the start");
    po.Register("remove-last-components", &remove_last,
                "Remove this many components from the end");
    po.Register("append-nnet", &append_nnet,
                "Append the components of this model");
    po.Register("append-proto", &append_proto,
                "Append components initialised from this prototype (its "
                "first <InputDim> defaults to the output dim)");
    po.Register("seed", &seed, "Seed for --append-proto");
    po.Register("freeze-components", &freeze,
                "Components to freeze, e.g. 0,2,4:6");
    po.Register("unfreeze-components", &unfreeze,
                "Components to unfreeze, e.g. 7");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    const int32 orig = nnet.NumComponents();
    if (remove_first < 0 || remove_last < 0 ||
        remove_first + remove_last >= nnet.NumComponents())
      LK_ERR << "Cannot remove " << remove_first << " + " << remove_last
             << " of " << nnet.NumComponents() << " components";
    for (int32 i = 0; i < remove_last; i++)
      nnet.RemoveComponent(nnet.NumComponents() - 1);
    for (int32 i = 0; i < remove_first; i++) nnet.RemoveComponent(0);
    if (!append_nnet.empty()) {
      Nnet<BaseFloat> other;
      other.Read(append_nnet);
      nnet.AppendNnet(other);
    }
    if (!append_proto.empty()) {
      // The prototype starts where the network ends: prepend an <InputDim>
      // to its first component by building it with that input dim.
      Input in(append_proto);
      std::string text = "", line;
      bool first = true;
      while (std::getline(in.Stream(), line)) {
        std::string trimmed = line.substr(0, line.find('#'));
        if (first && trimmed.find('<') != std::string::npos &&
            trimmed.find("NnetProto>") == std::string::npos &&
            trimmed.find("<InputDim>") == std::string::npos) {
          line = trimmed + " <InputDim> " + std::to_string(nnet.OutputDim());
          first = false;
        } else if (trimmed.find('<') != std::string::npos &&
                   trimmed.find("NnetProto>") == std::string::npos) {
          first = false;
        }
        text += line + "\n";
      }
      std::istringstream is(text);
      Nnet<BaseFloat> added;
      InitNnetFromProto(is, PrintableRxfilename(append_proto), seed, &added);
      nnet.AppendNnet(added);
    }
    // A list freezes the components with parameters among those named
    // (so 2:5 may span nonlinearities); naming none of them is an error.
    for (int32 pass = 0; pass < 2; pass++) {
      const std::string &spec = pass == 0 ? freeze : unfreeze;
      if (spec.empty()) continue;
      std::vector<int32> idx;
      ParseIndexList(spec, nnet.NumComponents(), &idx);
      int32 n = 0;
      for (int32 c : idx)
        if (nnet.GetComponent(c).IsUpdatable()) {
          nnet.SetFrozen(c, pass == 0);
          n++;
        }
      if (n == 0)
        LK_ERR << "No component with parameters in '" << spec << "'";
    }
    nnet.Check();
    nnet.Write(po.GetArg(2), binary);
    LK_LOG << "Copied " << orig << " -> " << nnet.NumComponents()
           << " components to " << PrintableWxfilename(po.GetArg(2));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
