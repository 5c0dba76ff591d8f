/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#ifndef itkBiomechanicalModelSeriesWriter_h
#define itkBiomechanicalModelSeriesWriter_h

#include "DeformableBiomechanicalModelsExport.h"
#include "itkBiomechanicalModel.h"
#include "itkObject.h"

#include <vector>

namespace itk
{
/** \class BiomechanicalModelSeriesWriter
 * \brief Writes one model per frame of a sequence (Sermesant et al. 2003, section 5) as \c name_NNNN.vtu files
 * next to a ParaView \c .pvd collection that lists them with their times.
 *
 * Each AddFrame() writes the frame file and rewrites the collection, so an interrupted tracking run still
 * leaves a valid series of the frames done so far.
 *
 * \ingroup DeformableBiomechanicalModels
 */
class DeformableBiomechanicalModels_EXPORT BiomechanicalModelSeriesWriter : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BiomechanicalModelSeriesWriter);

  using Self = BiomechanicalModelSeriesWriter;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(BiomechanicalModelSeriesWriter, Object);

  /** The collection file; must end in .pvd. Frames go to the same folder. */
  itkSetStringMacro(FileName);
  itkGetStringMacro(FileName);

  /** Write one frame at the given time; returns the frame file's path. */
  std::string
  AddFrame(const BiomechanicalModel * model, double time);

  /** Frame files written so far, in order. */
  const std::vector<std::string> &
  GetFrameFileNames() const
  {
    return m_FrameFileNames;
  }

protected:
  BiomechanicalModelSeriesWriter() = default;
  ~BiomechanicalModelSeriesWriter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  std::string              m_FileName;
  std::vector<std::string> m_FrameFileNames;
  std::vector<double>      m_Times;
};
} // namespace itk

#endif
