# tree: phonetic context (ContextDependency), the event maps that tie HMM
# states to pdfs, tree statistics, question generation and decision-tree
# building.
LIB_DEPS_tree := matrix util base
