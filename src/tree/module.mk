# tree: phonetic context (ContextDependency) and the event maps that tie
# HMM states to pdfs.
LIB_DEPS_tree := util base
