// matrix/table-types.cc -- the one instantiation of matrix table types.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/table-types.h"

namespace lipkit {

#define LK_INSTANTIATE_TABLES(H)               \
  template class SequentialTableReader<H>;     \
  template class RandomAccessTableReader<H>;   \
  template class TableWriter<H>;
LK_INSTANTIATE_TABLES(MatrixHolder<float>)
LK_INSTANTIATE_TABLES(MatrixHolder<double>)
LK_INSTANTIATE_TABLES(VectorHolder<float>)
LK_INSTANTIATE_TABLES(VectorHolder<double>)
template class SequentialTableReader<CompressedMatrixHolder>;
template class TableWriter<CompressedMatrixHolder>;

namespace {
void CheckClosed(Input *in, const std::string &rxfilename) {
  int32 status = in->Close();
  if (status != 0)
    LK_ERR << "Command " << rxfilename << " exited with status " << status;
}
void CheckClosed(Output *out, const std::string &wxfilename) {
  if (!out->Close())
    LK_ERR << "Failed to write " << PrintableWxfilename(wxfilename);
}
}  // namespace

template <typename Real>
void ReadMatrixFile(const std::string &rxfilename, Matrix<Real> *m) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    ReadKaldiMatrix(in.Stream(), binary, m);
  } catch (const Error &e) {
    LK_ERR << "Failed to read a matrix from "
           << PrintableRxfilename(rxfilename) << ": " << e.message();
  }
  CheckClosed(&in, rxfilename);
}

template <typename Real>
void WriteMatrixFile(const std::string &wxfilename, bool binary,
                     const Matrix<Real> &m) {
  Output out(wxfilename, binary);
  WriteKaldiMatrix(out.Stream(), binary, m);
  CheckClosed(&out, wxfilename);
}

template <typename Real>
void ReadVectorFile(const std::string &rxfilename, Vector<Real> *v) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    ReadKaldiVector(in.Stream(), binary, v);
  } catch (const Error &e) {
    LK_ERR << "Failed to read a vector from "
           << PrintableRxfilename(rxfilename) << ": " << e.message();
  }
  CheckClosed(&in, rxfilename);
}

template <typename Real>
void WriteVectorFile(const std::string &wxfilename, bool binary,
                     const Vector<Real> &v) {
  Output out(wxfilename, binary);
  WriteKaldiVector(out.Stream(), binary, v);
  CheckClosed(&out, wxfilename);
}

template void ReadMatrixFile(const std::string &, Matrix<float> *);
template void ReadMatrixFile(const std::string &, Matrix<double> *);
template void WriteMatrixFile(const std::string &, bool, const Matrix<float> &);
template void WriteMatrixFile(const std::string &, bool,
                              const Matrix<double> &);
template void ReadVectorFile(const std::string &, Vector<float> *);
template void ReadVectorFile(const std::string &, Vector<double> *);
template void WriteVectorFile(const std::string &, bool, const Vector<float> &);
template void WriteVectorFile(const std::string &, bool,
                              const Vector<double> &);

}  // namespace lipkit
