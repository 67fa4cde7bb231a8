// util/table-types.h -- table typedefs for the non-matrix object types.
// (Matrix and vector tables are in matrix/table-types.h.)
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_TABLE_TYPES_H_
#define LIPKIT_UTIL_TABLE_TYPES_H_

#include <string>
#include <vector>

#include "util/kaldi-holder.h"
#include "util/kaldi-table.h"

namespace lipkit {

typedef SequentialTableReader<BasicVectorHolder<int32>>
    SequentialInt32VectorReader;
typedef RandomAccessTableReader<BasicVectorHolder<int32>>
    RandomAccessInt32VectorReader;
typedef TableWriter<BasicVectorHolder<int32>> Int32VectorWriter;

typedef SequentialTableReader<BasicVectorVectorHolder<int32>>
    SequentialInt32VectorVectorReader;
typedef RandomAccessTableReader<BasicVectorVectorHolder<int32>>
    RandomAccessInt32VectorVectorReader;
typedef TableWriter<BasicVectorVectorHolder<int32>> Int32VectorVectorWriter;

typedef SequentialTableReader<BasicHolder<int32>> SequentialInt32Reader;
typedef RandomAccessTableReader<BasicHolder<int32>> RandomAccessInt32Reader;
typedef TableWriter<BasicHolder<int32>> Int32Writer;

typedef SequentialTableReader<BasicHolder<float>> SequentialBaseFloatReader;
typedef RandomAccessTableReader<BasicHolder<float>> RandomAccessBaseFloatReader;
typedef TableWriter<BasicHolder<float>> BaseFloatWriter;

typedef SequentialTableReader<BasicHolder<double>> SequentialDoubleReader;
typedef RandomAccessTableReader<BasicHolder<double>> RandomAccessDoubleReader;
typedef TableWriter<BasicHolder<double>> DoubleWriter;

typedef SequentialTableReader<BasicHolder<bool>> SequentialBoolReader;
typedef RandomAccessTableReader<BasicHolder<bool>> RandomAccessBoolReader;
typedef TableWriter<BasicHolder<bool>> BoolWriter;

typedef SequentialTableReader<TokenHolder> SequentialTokenReader;
typedef RandomAccessTableReader<TokenHolder> RandomAccessTokenReader;
typedef TableWriter<TokenHolder> TokenWriter;

typedef SequentialTableReader<TokenVectorHolder> SequentialTokenVectorReader;
typedef RandomAccessTableReader<TokenVectorHolder>
    RandomAccessTokenVectorReader;
typedef TableWriter<TokenVectorHolder> TokenVectorWriter;

typedef SequentialTableReader<LineHolder> SequentialLineReader;
typedef RandomAccessTableReader<LineHolder> RandomAccessLineReader;
typedef TableWriter<LineHolder> LineWriter;

// Instantiated once in table-types.cc (keeps compile times down).
#define LK_DECLARE_TABLES(H)                          \
  extern template class SequentialTableReader<H>;     \
  extern template class RandomAccessTableReader<H>;   \
  extern template class TableWriter<H>;
LK_DECLARE_TABLES(BasicVectorHolder<int32>)
LK_DECLARE_TABLES(BasicVectorVectorHolder<int32>)
LK_DECLARE_TABLES(BasicHolder<int32>)
LK_DECLARE_TABLES(BasicHolder<float>)
LK_DECLARE_TABLES(BasicHolder<double>)
LK_DECLARE_TABLES(BasicHolder<bool>)
LK_DECLARE_TABLES(TokenHolder)
LK_DECLARE_TABLES(TokenVectorHolder)
LK_DECLARE_TABLES(LineHolder)

}  // namespace lipkit

#endif  // LIPKIT_UTIL_TABLE_TYPES_H_
