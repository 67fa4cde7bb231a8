// util/table-types.cc -- the one instantiation of the common table types.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/table-types.h"

namespace lipkit {

#define LK_INSTANTIATE_TABLES(H)               \
  template class SequentialTableReader<H>;     \
  template class RandomAccessTableReader<H>;   \
  template class TableWriter<H>;
LK_INSTANTIATE_TABLES(BasicVectorHolder<int32>)
LK_INSTANTIATE_TABLES(BasicVectorVectorHolder<int32>)
LK_INSTANTIATE_TABLES(BasicHolder<int32>)
LK_INSTANTIATE_TABLES(BasicHolder<float>)
LK_INSTANTIATE_TABLES(BasicHolder<double>)
LK_INSTANTIATE_TABLES(BasicHolder<bool>)
LK_INSTANTIATE_TABLES(TokenHolder)
LK_INSTANTIATE_TABLES(TokenVectorHolder)
LK_INSTANTIATE_TABLES(LineHolder)

}  // namespace lipkit
