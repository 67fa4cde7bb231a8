// matrix/table-types.h -- table typedefs for matrices and vectors.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_TABLE_TYPES_H_
#define LIPKIT_MATRIX_TABLE_TYPES_H_

#include "matrix/compressed-matrix.h"
#include "matrix/kaldi-matrix.h"
#include "util/kaldi-table.h"
#include "util/table-types.h"

namespace lipkit {

typedef SequentialTableReader<MatrixHolder<BaseFloat>>
    SequentialBaseFloatMatrixReader;
typedef RandomAccessTableReader<MatrixHolder<BaseFloat>>
    RandomAccessBaseFloatMatrixReader;
typedef TableWriter<MatrixHolder<BaseFloat>> BaseFloatMatrixWriter;

typedef SequentialTableReader<MatrixHolder<double>>
    SequentialDoubleMatrixReader;
typedef RandomAccessTableReader<MatrixHolder<double>>
    RandomAccessDoubleMatrixReader;
typedef TableWriter<MatrixHolder<double>> DoubleMatrixWriter;

typedef SequentialTableReader<VectorHolder<BaseFloat>>
    SequentialBaseFloatVectorReader;
typedef RandomAccessTableReader<VectorHolder<BaseFloat>>
    RandomAccessBaseFloatVectorReader;
typedef TableWriter<VectorHolder<BaseFloat>> BaseFloatVectorWriter;

typedef SequentialTableReader<VectorHolder<double>>
    SequentialDoubleVectorReader;
typedef RandomAccessTableReader<VectorHolder<double>>
    RandomAccessDoubleVectorReader;
typedef TableWriter<VectorHolder<double>> DoubleVectorWriter;

typedef SequentialTableReader<CompressedMatrixHolder>
    SequentialCompressedMatrixReader;
typedef TableWriter<CompressedMatrixHolder> CompressedMatrixWriter;

LK_DECLARE_TABLES(MatrixHolder<float>)
LK_DECLARE_TABLES(MatrixHolder<double>)
LK_DECLARE_TABLES(VectorHolder<float>)
LK_DECLARE_TABLES(VectorHolder<double>)
extern template class SequentialTableReader<CompressedMatrixHolder>;
extern template class TableWriter<CompressedMatrixHolder>;

/// Reads a single matrix from an rxfilename (not a table), e.g. a
/// transform or a stats file: binary or text, as Kaldi's ReadKaldiObject.
template <typename Real>
void ReadMatrixFile(const std::string &rxfilename, Matrix<Real> *m);
/// Writes a single matrix to a wxfilename.
template <typename Real>
void WriteMatrixFile(const std::string &wxfilename, bool binary,
                     const Matrix<Real> &m);
template <typename Real>
void ReadVectorFile(const std::string &rxfilename, Vector<Real> *v);
template <typename Real>
void WriteVectorFile(const std::string &wxfilename, bool binary,
                     const Vector<Real> &v);

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_TABLE_TYPES_H_
