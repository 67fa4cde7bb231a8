// tree/build-tree.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "tree/build-tree.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <random>
#include <sstream>
#include <tuple>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

// ---------------------------------------------------------------- Questions

void Questions::SetQuestionsOf(int32 key,
                               const std::vector<std::vector<int32>> &qs) {
  std::vector<std::vector<int32>> sorted(qs);
  for (auto &q : sorted) {
    std::sort(q.begin(), q.end());
    q.erase(std::unique(q.begin(), q.end()), q.end());
  }
  q_[key] = sorted;
}

const std::vector<std::vector<int32>> &Questions::QuestionsOf(int32 key) const {
  auto it = q_.find(key);
  if (it == q_.end()) LK_ERR << "No questions for key " << key;
  return it->second;
}

std::vector<int32> Questions::Keys() const {
  std::vector<int32> keys;
  for (const auto &p : q_) keys.push_back(p.first);
  return keys;
}

void Questions::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<Questions>");
  WriteToken(os, binary, "<NumKeys>");
  WriteBasicType(os, binary, static_cast<int32>(q_.size()));
  if (!binary) os << '\n';
  for (const auto &p : q_) {
    WriteToken(os, binary, "<Key>");
    WriteBasicType(os, binary, p.first);
    WriteToken(os, binary, "<NumQuestions>");
    WriteBasicType(os, binary, static_cast<int32>(p.second.size()));
    if (!binary) os << '\n';
    for (const auto &q : p.second) WriteIntegerVector(os, binary, q);
  }
  WriteToken(os, binary, "</Questions>");
  if (!binary) os << '\n';
}

void Questions::Read(std::istream &is, bool binary) {
  q_.clear();
  ExpectToken(is, binary, "<Questions>");
  ExpectToken(is, binary, "<NumKeys>");
  int32 num_keys;
  ReadBasicType(is, binary, &num_keys);
  if (num_keys < 0 || num_keys > 10000)
    LK_ERR << "Questions: bad number of keys " << num_keys;
  for (int32 k = 0; k < num_keys; ++k) {
    ExpectToken(is, binary, "<Key>");
    int32 key, n;
    ReadBasicType(is, binary, &key);
    ExpectToken(is, binary, "<NumQuestions>");
    ReadBasicType(is, binary, &n);
    if (n < 0 || n > 10000000)
      LK_ERR << "Questions: bad number of questions " << n << " for key " << key;
    std::vector<std::vector<int32>> qs(n);
    for (auto &q : qs) ReadIntegerVector(is, binary, &q);
    SetQuestionsOf(key, qs);
  }
  ExpectToken(is, binary, "</Questions>");
}

Questions CompileQuestions(const std::vector<std::vector<int32>> &phone_questions,
                           int32 context_width, int32 max_num_pdf_classes) {
  Questions q;
  std::vector<std::vector<int32>> phone_qs(phone_questions);
  for (auto &s : phone_qs) std::sort(s.begin(), s.end());
  std::sort(phone_qs.begin(), phone_qs.end());
  phone_qs.erase(std::unique(phone_qs.begin(), phone_qs.end()), phone_qs.end());
  for (int32 n = 0; n < context_width; ++n) q.SetQuestionsOf(n, phone_qs);
  std::vector<std::vector<int32>> pdf_qs;
  for (int32 i = 0; i + 1 < max_num_pdf_classes; ++i) {
    std::vector<int32> s;
    for (int32 j = 0; j <= i; ++j) s.push_back(j);
    pdf_qs.push_back(s);
  }
  q.SetQuestionsOf(kPdfClass, pdf_qs);
  return q;
}

// ---------------------------------------------------------------- text files

static bool ParseIntegerLine(const std::string &line, std::vector<int32> *v) {
  std::vector<std::string> f;
  SplitStringToVector(line, " \t\r", true, &f);
  v->resize(f.size());
  for (size_t i = 0; i < f.size(); ++i)
    if (!ConvertStringToInteger(f[i], &(*v)[i])) return false;
  return true;
}

void ReadIntegerSets(const std::string &rxfilename,
                     std::vector<std::vector<int32>> *sets) {
  Input in(rxfilename);
  sets->clear();
  std::string line;
  int32 line_no = 0;
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<int32> s;
    if (!ParseIntegerLine(line, &s))
      LK_ERR << PrintableRxfilename(rxfilename) << " line " << line_no
             << ": expected integers, got '" << line << "'";
    if (s.empty()) continue;
    for (int32 p : s)
      if (p <= 0)
        LK_ERR << PrintableRxfilename(rxfilename) << " line " << line_no
               << ": expected positive phone ids, got '" << line << "'";
    sets->push_back(s);
  }
  if (in.Close() != 0) LK_ERR << "Error reading " << PrintableRxfilename(rxfilename);
}

void WriteIntegerSets(const std::string &wxfilename,
                      const std::vector<std::vector<int32>> &sets) {
  WriteKaldiObjectAtomic(wxfilename, false, [&](std::ostream &os) {
    for (const auto &s : sets) {
      for (size_t i = 0; i < s.size(); ++i) os << (i ? " " : "") << s[i];
      os << '\n';
    }
  });
}

void ReadRootsFile(const std::string &rxfilename, std::vector<TreeRoot> *roots) {
  Input in(rxfilename);
  roots->clear();
  std::string line;
  int32 line_no = 0;
  std::vector<int32> seen;
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    TreeRoot r;
    if (f.size() < 3 || (f[0] != "shared" && f[0] != "not-shared") ||
        (f[1] != "split" && f[1] != "not-split"))
      LK_ERR << "Roots file " << PrintableRxfilename(rxfilename) << " line "
             << line_no << ": expected 'shared|not-shared split|not-split "
             << "<phones>', got '" << line << "'";
    r.shared = f[0] == "shared";
    r.split = f[1] == "split";
    for (size_t i = 2; i < f.size(); ++i) {
      int32 p;
      if (!ConvertStringToInteger(f[i], &p) || p <= 0)
        LK_ERR << "Roots file " << PrintableRxfilename(rxfilename) << " line "
               << line_no << ": expected positive phone ids, got '" << f[i]
               << "'";
      r.phones.push_back(p);
    }
    std::sort(r.phones.begin(), r.phones.end());
    for (size_t i = 0; i < r.phones.size(); ++i) {
      if ((i > 0 && r.phones[i] == r.phones[i - 1]) ||
          std::find(seen.begin(), seen.end(), r.phones[i]) != seen.end())
        LK_ERR << "Roots file " << PrintableRxfilename(rxfilename) << " line "
               << line_no << ": phone " << r.phones[i]
               << " appears more than once";
      seen.push_back(r.phones[i]);
    }
    roots->push_back(r);
  }
  if (in.Close() != 0) LK_ERR << "Error reading " << PrintableRxfilename(rxfilename);
  if (roots->empty())
    LK_ERR << "Roots file " << PrintableRxfilename(rxfilename) << " is empty";
}

// ---------------------------------------------------------------- options

void BuildTreeOptions::Register(OptionsItf *opts) {
  opts->Register("max-leaves", &max_leaves,
                 "Maximum number of leaves of the tree (0: no limit)");
  opts->Register("thresh", &thresh,
                 "Minimum log-likelihood gain of a split");
  opts->Register("cluster-thresh", &cluster_thresh,
                 "Leaves of one root whose merge costs less log-likelihood "
                 "than this are merged; -1: the smallest split made; 0: none");
  opts->Register("min-count", &min_count,
                 "Minimum count (frames) of each side of a split");
  opts->Register("central-position", &central_position,
                 "Central position in the phone context window [must match "
                 "acc-tree-stats]");
}

void BuildTreeOptions::Validate() const {
  if (max_leaves < 0) LK_ERR << "--max-leaves must be >= 0, got " << max_leaves;
  if (thresh < 0) LK_ERR << "--thresh must be >= 0, got " << thresh;
  if (thresh <= 0 && max_leaves <= 0)
    LK_ERR << "--thresh=0 needs a --max-leaves limit";
  if (min_count < 0) LK_ERR << "--min-count must be >= 0, got " << min_count;
  if (central_position < 0)
    LK_ERR << "--central-position must be >= 0, got " << central_position;
}

std::string BuildTreeOptions::ToString() const {
  std::ostringstream os;
  os << "max-leaves=" << max_leaves << " thresh=" << thresh
     << " cluster-thresh=" << cluster_thresh << " min-count=" << min_count
     << " central-position=" << central_position;
  return os.str();
}

// ---------------------------------------------------------------- building

namespace {

// The tree while it is built: nodes refer to each other by index.
struct Node {
  EventMap::Kind kind = EventMap::kConstant;
  int32 key = 0;
  std::vector<int32> yes_set;   // split
  std::vector<int32> children;  // table: entries (-1 for NULL); split: yes, no
  int32 leaf = -1;              // constant: leaf id
};

struct Leaf {
  int32 node = -1, root = -1;
  bool alive = true;
  std::vector<int32> events;  // indices into the stats
  GaussStats stats;
};

struct SplitChoice {
  double gain = 0.0;
  int32 key = 0;
  std::vector<int32> yes_set;
};

class TreeBuilder {
 public:
  TreeBuilder(const Questions &q, const std::vector<TreeRoot> &roots,
              const std::vector<int32> &num_pdf_classes,
              const BuildTreeStats &stats, const BuildTreeOptions &opts)
      : q_(q), roots_(roots), npc_(num_pdf_classes), stats_(stats),
        opts_(opts) {}

  std::unique_ptr<EventMap> Build(BuildTreeSummary *summary);

 private:
  int32 NewLeaf(int32 root) {
    Node n;
    n.leaf = static_cast<int32>(leaves_.size());
    nodes_.push_back(n);
    Leaf l;
    l.node = static_cast<int32>(nodes_.size()) - 1;
    l.root = root;
    leaves_.push_back(l);
    return l.node;
  }
  int32 RootNode(int32 r);
  int32 Stub(const std::vector<int32> &set_ids);
  bool MapToLeaf(const EventType &event, int32 *leaf) const;
  bool BestSplit(const Leaf &leaf, SplitChoice *choice) const;
  std::unique_ptr<EventMap> ToEventMap(int32 node,
                                       const std::vector<int32> &leaf_to_pdf) const;
  void Renumber(int32 node, const std::vector<int32> &leaf_to_cluster,
                std::vector<int32> *cluster_to_pdf, int32 *next) const;

  const Questions &q_;
  const std::vector<TreeRoot> &roots_;
  const std::vector<int32> &npc_;
  const BuildTreeStats &stats_;
  const BuildTreeOptions &opts_;
  std::vector<Node> nodes_;
  std::vector<Leaf> leaves_;
  int32 top_ = -1;
};

int32 TreeBuilder::RootNode(int32 r) {
  const TreeRoot &root = roots_[r];
  if (root.shared) return NewLeaf(r);
  int32 max_classes = 0;
  for (int32 p : root.phones) max_classes = std::max(max_classes, npc_[p]);
  Node table;
  table.kind = EventMap::kTable;
  table.key = kPdfClass;
  for (int32 c = 0; c < max_classes; ++c) table.children.push_back(NewLeaf(r));
  nodes_.push_back(table);
  return static_cast<int32>(nodes_.size()) - 1;
}

// Kaldi's GetStubMap: a table on the central phone when the sets are single
// phones, otherwise a balanced split over the sets.
int32 TreeBuilder::Stub(const std::vector<int32> &set_ids) {
  LK_ASSERT(!set_ids.empty());
  if (set_ids.size() == 1) return RootNode(set_ids[0]);
  bool singletons = true;
  int32 max_phone = 0;
  for (int32 s : set_ids) {
    if (roots_[s].phones.size() != 1) singletons = false;
    max_phone = std::max(max_phone, roots_[s].phones.back());
  }
  if (singletons) {
    Node table;
    table.kind = EventMap::kTable;
    table.key = opts_.central_position;
    table.children.assign(max_phone + 1, -1);
    for (int32 s : set_ids) table.children[roots_[s].phones[0]] = RootNode(s);
    nodes_.push_back(table);
    return static_cast<int32>(nodes_.size()) - 1;
  }
  size_t half = set_ids.size() / 2;
  std::vector<int32> a(set_ids.begin(), set_ids.begin() + half),
      b(set_ids.begin() + half, set_ids.end());
  Node split;
  split.kind = EventMap::kSplit;
  split.key = opts_.central_position;
  for (int32 s : a)
    split.yes_set.insert(split.yes_set.end(), roots_[s].phones.begin(),
                         roots_[s].phones.end());
  std::sort(split.yes_set.begin(), split.yes_set.end());
  int32 yes = Stub(a), no = Stub(b);
  split.children = {yes, no};
  nodes_.push_back(split);
  return static_cast<int32>(nodes_.size()) - 1;
}

bool TreeBuilder::MapToLeaf(const EventType &event, int32 *leaf) const {
  int32 n = top_;
  while (true) {
    const Node &node = nodes_[n];
    if (node.kind == EventMap::kConstant) {
      *leaf = node.leaf;
      return true;
    }
    int32 value;
    if (!EventValue(event, node.key, &value)) return false;
    if (node.kind == EventMap::kTable) {
      if (value < 0 || value >= static_cast<int32>(node.children.size()) ||
          node.children[value] < 0)
        return false;
      n = node.children[value];
    } else {
      bool yes = std::binary_search(node.yes_set.begin(), node.yes_set.end(), value);
      n = node.children[yes ? 0 : 1];
    }
  }
}

// The best (key, question) for a leaf: keys that every event of the leaf
// has (a context-independent phone's events lack the context keys, so they
// are never asked about context), each side at least --min-count.
bool TreeBuilder::BestSplit(const Leaf &leaf, SplitChoice *choice) const {
  bool found = false;
  const double base = leaf.stats.Objf();
  for (int32 key : q_.Keys()) {
    std::map<int32, GaussStats> by_value;
    bool all_have = true;
    for (int32 e : leaf.events) {
      int32 value;
      if (!EventValue(stats_[e].first, key, &value)) {
        all_have = false;
        break;
      }
      by_value[value].Add(stats_[e].second);
    }
    if (!all_have || by_value.size() < 2) continue;
    for (const auto &question : q_.QuestionsOf(key)) {
      GaussStats yes;
      for (const auto &vs : by_value)
        if (std::binary_search(question.begin(), question.end(), vs.first))
          yes.Add(vs.second);
      if (yes.Count() <= 0.0 || yes.Count() >= leaf.stats.Count()) continue;
      GaussStats no(leaf.stats);
      no.Sub(yes);
      if (yes.Count() < opts_.min_count || no.Count() < opts_.min_count) continue;
      if (no.Count() <= 0.0) continue;
      double gain = yes.Objf() + no.Objf() - base;
      if (!found || gain > choice->gain) {
        found = true;
        choice->gain = gain;
        choice->key = key;
        choice->yes_set = question;
      }
    }
  }
  return found;
}

void TreeBuilder::Renumber(int32 node, const std::vector<int32> &leaf_to_cluster,
                           std::vector<int32> *cluster_to_pdf, int32 *next) const {
  const Node &n = nodes_[node];
  if (n.kind == EventMap::kConstant) {
    int32 c = leaf_to_cluster[n.leaf];
    if ((*cluster_to_pdf)[c] < 0) (*cluster_to_pdf)[c] = (*next)++;
    return;
  }
  for (int32 child : n.children)
    if (child >= 0) Renumber(child, leaf_to_cluster, cluster_to_pdf, next);
}

std::unique_ptr<EventMap> TreeBuilder::ToEventMap(
    int32 node, const std::vector<int32> &leaf_to_pdf) const {
  const Node &n = nodes_[node];
  if (n.kind == EventMap::kConstant) return EventMap::Constant(leaf_to_pdf[n.leaf]);
  if (n.kind == EventMap::kTable) {
    std::vector<std::unique_ptr<EventMap>> table;
    for (int32 child : n.children)
      table.push_back(child >= 0 ? ToEventMap(child, leaf_to_pdf) : nullptr);
    return EventMap::Table(n.key, std::move(table));
  }
  return EventMap::Split(n.key, n.yes_set, ToEventMap(n.children[0], leaf_to_pdf),
                         ToEventMap(n.children[1], leaf_to_pdf));
}

std::unique_ptr<EventMap> TreeBuilder::Build(BuildTreeSummary *summary) {
  opts_.Validate();
  if (stats_.empty()) LK_ERR << "No tree statistics";
  std::vector<int32> set_ids;
  for (size_t r = 0; r < roots_.size(); ++r) {
    const TreeRoot &root = roots_[r];
    for (int32 p : root.phones)
      if (p >= static_cast<int32>(npc_.size()) || npc_[p] <= 0)
        LK_ERR << "The roots file names phone " << p
               << ", which is not in the topology";
    if (root.split && !root.shared)
      LK_ERR << "Roots: splitting a not-shared root is not supported (phones "
             << root.phones.front() << " ...): use 'shared split' or "
             << "'not-shared not-split'";
    set_ids.push_back(static_cast<int32>(r));
  }
  top_ = Stub(set_ids);
  *summary = BuildTreeSummary();
  summary->num_stub_leaves = static_cast<int32>(leaves_.size());

  // Every event goes to the leaf of its root.
  for (size_t e = 0; e < stats_.size(); ++e) {
    int32 leaf;
    if (!MapToLeaf(stats_[e].first, &leaf))
      LK_ERR << "Tree statistics for event " << EventToString(stats_[e].first)
             << " map to no root: check that every phone is in the roots file "
             << "and that --context-width/--central-position match "
             << "acc-tree-stats";
    leaves_[leaf].events.push_back(static_cast<int32>(e));
    leaves_[leaf].stats.Add(stats_[e].second);
  }
  for (const auto &l : leaves_) summary->total_count += l.stats.Count();

  // Greedy splitting: always the leaf whose best split gains most.  Ties go
  // to the older leaf so that the result does not depend on heap order.
  typedef std::tuple<double, int32> Entry;  // gain, -leaf
  std::priority_queue<Entry> queue;
  std::vector<SplitChoice> choice(leaves_.size());
  auto consider = [&](int32 l) {
    if (!roots_[leaves_[l].root].split) return;
    if (choice.size() <= static_cast<size_t>(l)) choice.resize(l + 1);
    if (BestSplit(leaves_[l], &choice[l])) queue.emplace(choice[l].gain, -l);
  };
  for (size_t l = 0; l < leaves_.size(); ++l) consider(static_cast<int32>(l));
  int32 num_leaves = static_cast<int32>(leaves_.size());
  std::vector<double> root_gain(roots_.size(), 0.0);
  double smallest = 0.0;
  bool any_split = false;
  while (!queue.empty()) {
    double gain = std::get<0>(queue.top());
    int32 l = -std::get<1>(queue.top());
    if (gain <= opts_.thresh) break;
    if (opts_.max_leaves > 0 && num_leaves >= opts_.max_leaves) break;
    queue.pop();
    SplitChoice c = choice[l];
    int32 root = leaves_[l].root;
    std::vector<int32> events = leaves_[l].events;
    leaves_[l].alive = false;
    int32 yes_node = NewLeaf(root), no_node = NewLeaf(root);
    int32 yes_leaf = nodes_[yes_node].leaf, no_leaf = nodes_[no_node].leaf;
    for (int32 e : events) {
      int32 value = 0;
      EventValue(stats_[e].first, c.key, &value);
      int32 target = std::binary_search(c.yes_set.begin(), c.yes_set.end(), value)
                         ? yes_leaf : no_leaf;
      leaves_[target].events.push_back(e);
      leaves_[target].stats.Add(stats_[e].second);
    }
    Node &node = nodes_[leaves_[l].node];
    node.kind = EventMap::kSplit;
    node.key = c.key;
    node.yes_set = c.yes_set;
    node.children = {yes_node, no_node};
    node.leaf = -1;
    ++num_leaves;
    summary->split_gain += gain;
    root_gain[root] += gain;
    smallest = any_split ? std::min(smallest, gain) : gain;
    any_split = true;
    LK_VLOG(2) << "Split leaf " << l << " on key " << c.key << ": gain " << gain;
    consider(yes_leaf);
    consider(no_leaf);
  }
  summary->num_leaves_split = num_leaves;
  summary->smallest_split = smallest;

  // Bottom-up merging within each root (Kaldi's ClusterEventMapRestrictedByMap).
  double cluster_thresh = opts_.cluster_thresh < 0 ? smallest : opts_.cluster_thresh;
  std::vector<int32> leaf_to_cluster(leaves_.size());
  for (size_t l = 0; l < leaves_.size(); ++l) leaf_to_cluster[l] = static_cast<int32>(l);
  if (cluster_thresh > 0) {
    for (size_t r = 0; r < roots_.size(); ++r) {
      std::vector<int32> members;
      for (size_t l = 0; l < leaves_.size(); ++l)
        if (leaves_[l].alive && leaves_[l].root == static_cast<int32>(r) &&
            leaves_[l].stats.Count() > 0)
          members.push_back(static_cast<int32>(l));
      if (members.size() < 2) continue;
      std::vector<GaussStats> cl;
      std::vector<double> objf;
      std::vector<int32> version;
      for (int32 l : members) {
        cl.push_back(leaves_[l].stats);
        objf.push_back(leaves_[l].stats.Objf());
        version.push_back(0);
      }
      std::vector<int32> owner(members.size());
      for (size_t i = 0; i < owner.size(); ++i) owner[i] = static_cast<int32>(i);
      // cost, i, j, version i, version j (smallest cost first)
      typedef std::tuple<double, int32, int32, int32, int32> Pair;
      std::priority_queue<Pair, std::vector<Pair>, std::greater<Pair>> pq;
      auto cost = [&](int32 i, int32 j) {
        GaussStats m(cl[i]);
        m.Add(cl[j]);
        return objf[i] + objf[j] - m.Objf();
      };
      for (size_t i = 0; i < cl.size(); ++i)
        for (size_t j = i + 1; j < cl.size(); ++j)
          pq.emplace(cost(i, j), i, j, 0, 0);
      std::vector<bool> alive(cl.size(), true);
      while (!pq.empty()) {
        double d;
        int32 i, j, vi, vj;
        std::tie(d, i, j, vi, vj) = pq.top();
        if (!alive[i] || !alive[j] || vi != version[i] || vj != version[j]) {
          pq.pop();
          continue;
        }
        if (d > cluster_thresh) break;
        pq.pop();
        GaussStats before_i(cl[i]);
        cl[i].Add(cl[j]);
        double new_objf = cl[i].Objf();
        summary->cluster_change += new_objf - objf[i] - objf[j];
        objf[i] = new_objf;
        alive[j] = false;
        ++version[i];
        for (size_t k = 0; k < owner.size(); ++k)
          if (owner[k] == j) owner[k] = i;
        for (size_t k = 0; k < cl.size(); ++k)
          if (alive[k] && static_cast<int32>(k) != i) {
            int32 a = std::min<int32>(i, k), b = std::max<int32>(i, k);
            pq.emplace(cost(a, b), a, b, version[a], version[b]);
          }
      }
      for (size_t m = 0; m < members.size(); ++m)
        leaf_to_cluster[members[m]] = members[owner[m]];
    }
  }

  std::vector<int32> cluster_to_pdf(leaves_.size(), -1);
  int32 next = 0;
  Renumber(top_, leaf_to_cluster, &cluster_to_pdf, &next);
  std::vector<int32> leaf_to_pdf(leaves_.size(), -1);
  for (size_t l = 0; l < leaves_.size(); ++l)
    leaf_to_pdf[l] = cluster_to_pdf[leaf_to_cluster[l]];
  summary->num_leaves = next;

  for (size_t r = 0; r < roots_.size(); ++r) {
    BuildTreeSummary::Root rs;
    rs.phones = roots_[r].phones;
    rs.gain = root_gain[r];
    std::vector<int32> pdfs;
    for (size_t l = 0; l < leaves_.size(); ++l)
      if (leaves_[l].alive && leaves_[l].root == static_cast<int32>(r)) {
        pdfs.push_back(leaf_to_pdf[l]);
        rs.count += leaves_[l].stats.Count();
      }
    std::sort(pdfs.begin(), pdfs.end());
    rs.num_leaves = static_cast<int32>(std::unique(pdfs.begin(), pdfs.end()) - pdfs.begin());
    summary->roots.push_back(rs);
  }
  return ToEventMap(top_, leaf_to_pdf);
}

}  // namespace

std::unique_ptr<EventMap> BuildTree(const Questions &questions,
                                    const std::vector<TreeRoot> &roots,
                                    const std::vector<int32> &num_pdf_classes,
                                    const BuildTreeStats &stats,
                                    const BuildTreeOptions &opts,
                                    BuildTreeSummary *summary) {
  TreeBuilder builder(questions, roots, num_pdf_classes, stats, opts);
  return builder.Build(summary);
}

// ---------------------------------------------------------------- questions

static double SumObjf(const std::vector<GaussStats> &points,
                      const std::vector<int32> &assignment, GaussStats *c) {
  c[0] = GaussStats();
  c[1] = GaussStats();
  for (size_t i = 0; i < points.size(); ++i) c[assignment[i]].Add(points[i]);
  return c[0].Objf() + c[1].Objf();
}

double TwoWayKMeans(const std::vector<GaussStats> &points, int32 num_tries,
                    uint32 seed, std::vector<int32> *assignment) {
  const int32 n = static_cast<int32>(points.size());
  assignment->assign(n, 0);
  if (n < 2) return 0.0;
  GaussStats all;
  for (const auto &p : points) all.Add(p);
  const double base = all.Objf();
  double best = base;
  std::vector<int32> best_assign(n, 0);
  for (int32 t = 0; t < num_tries; ++t) {
    std::mt19937 rng(seed + 7919u * static_cast<uint32>(t));
    std::vector<int32> a(n);
    std::vector<int32> size(2, 0);
    for (int32 i = 0; i < n; ++i) ++size[a[i] = static_cast<int32>(rng() % 2)];
    if (size[0] == 0 || size[1] == 0) {
      int32 i = static_cast<int32>(rng() % n);
      --size[a[i]];
      a[i] = 1 - a[i];
      ++size[a[i]];
    }
    GaussStats c[2];
    double total = SumObjf(points, a, c);
    // Move single points while that raises the total (a local optimum of
    // the likelihood, as Kaldi's RefineClusters finds).
    for (int32 iter = 0; iter < 100; ++iter) {
      bool moved = false;
      for (int32 i = 0; i < n; ++i) {
        int32 from = a[i], to = 1 - from;
        if (size[from] == 1 || points[i].Count() <= 0.0) continue;
        GaussStats f(c[from]), g(c[to]);
        f.Sub(points[i]);
        g.Add(points[i]);
        double now = f.Objf() + g.Objf();
        if (now > total + 1e-9 * std::fabs(total)) {
          c[from] = f;
          c[to] = g;
          total = now;
          a[i] = to;
          --size[from];
          ++size[to];
          moved = true;
        }
      }
      if (!moved) break;
    }
    if (total > best) {
      best = total;
      best_assign = a;
    }
  }
  *assignment = best_assign;
  return best - base;
}

void AutomaticallyObtainQuestions(const BuildTreeStats &stats,
                                  const std::vector<std::vector<int32>> &phone_sets_in,
                                  const std::vector<int32> &pdf_classes,
                                  int32 central_position,
                                  std::vector<std::vector<int32>> *questions) {
  std::vector<std::vector<int32>> sets(phone_sets_in);
  std::map<int32, int32> phone_to_set;
  for (size_t s = 0; s < sets.size(); ++s) {
    std::sort(sets[s].begin(), sets[s].end());
    if (sets[s].empty()) LK_ERR << "Empty phone set " << s;
    for (int32 p : sets[s])
      if (!phone_to_set.emplace(p, static_cast<int32>(s)).second)
        LK_ERR << "Phone " << p << " is in more than one phone set";
  }
  if (sets.empty()) LK_ERR << "No phone sets";
  std::vector<GaussStats> points(sets.size());
  std::vector<int32> unlisted;
  for (const auto &st : stats) {
    int32 pc, phone;
    if (!EventValue(st.first, kPdfClass, &pc) ||
        !std::binary_search(pdf_classes.begin(), pdf_classes.end(), pc))
      continue;
    if (!EventValue(st.first, central_position, &phone))
      LK_ERR << "Tree statistics for event " << EventToString(st.first)
             << " have no central phone (key " << central_position << ")";
    auto it = phone_to_set.find(phone);
    if (it == phone_to_set.end()) {
      unlisted.push_back(phone);
      continue;
    }
    points[it->second].Add(st.second);
  }
  std::sort(unlisted.begin(), unlisted.end());
  unlisted.erase(std::unique(unlisted.begin(), unlisted.end()), unlisted.end());
  for (int32 p : unlisted)
    LK_WARN << "Phone " << p << " has statistics but is in no phone set";
  for (size_t s = 0; s < sets.size(); ++s)
    if (points[s].Count() <= 0.0)
      LK_WARN << "No statistics for the phone set starting with phone "
              << sets[s][0];

  // Top-down: split the cluster whose two-way split gains most, until no
  // split gains (every cluster is one set, or its sets have no data).
  struct Cluster {
    std::vector<int32> members;  // set indices
    double gain = 0.0;
    std::vector<int32> assign;
  };
  std::vector<Cluster> clusters(1);
  for (size_t s = 0; s < sets.size(); ++s) clusters[0].members.push_back(static_cast<int32>(s));
  auto evaluate = [&](Cluster *c) {
    std::vector<GaussStats> pts;
    for (int32 m : c->members) pts.push_back(points[m]);
    c->gain = TwoWayKMeans(pts, 10, 1234u, &c->assign);
  };
  evaluate(&clusters[0]);
  std::priority_queue<std::tuple<double, int32>> queue;  // gain, -cluster
  queue.emplace(clusters[0].gain, 0);
  while (!queue.empty()) {
    double gain = std::get<0>(queue.top());
    int32 ci = -std::get<1>(queue.top());
    queue.pop();
    if (gain <= 0.0 || clusters[ci].members.size() < 2) continue;
    Cluster a, b;
    for (size_t i = 0; i < clusters[ci].members.size(); ++i)
      (clusters[ci].assign[i] == 0 ? a : b).members.push_back(clusters[ci].members[i]);
    for (Cluster *c : {&a, &b}) {
      evaluate(c);
      clusters.push_back(*c);
      int32 id = static_cast<int32>(clusters.size()) - 1;
      queue.emplace(clusters[id].gain, -id);
    }
  }
  std::vector<std::vector<int32>> out;
  for (const auto &c : clusters) {
    std::vector<int32> phones;
    for (int32 m : c.members) phones.insert(phones.end(), sets[m].begin(), sets[m].end());
    std::sort(phones.begin(), phones.end());
    out.push_back(phones);
  }
  for (const auto &s : sets) out.push_back(s);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  questions->clear();
  for (auto &q : out)
    if (!q.empty()) questions->push_back(q);
}

}  // namespace lipkit
