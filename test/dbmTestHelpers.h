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
#ifndef dbmTestHelpers_h
#define dbmTestHelpers_h

// Small fixtures shared by the test files: known meshes and scratch paths.

#include "itkCommand.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkProcessObject.h"
#include "itkBiomechanicalModel.h"
#include "itkTetrahedronGeometry.h"

#include "itksys/SystemTools.hxx"

#include <string>
#include <vector>

namespace dbm_test
{
using ModelType = itk::BiomechanicalModel;
using PointType = ModelType::PointType;

/** A copy of the image with value at the voxels whose index satisfies damaged(index): data missing from a study
 * (blank or non-finite slices and frames). */
template <typename TImage, typename TPredicate>
typename TImage::Pointer
WithVoxelsSet(const TImage * image, const TPredicate & damaged, typename TImage::PixelType value)
{
  auto copy = TImage::New();
  copy->CopyInformation(image);
  copy->SetRegions(image->GetLargestPossibleRegion());
  copy->Allocate();
  itk::ImageRegionConstIterator<TImage>     from(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIteratorWithIndex<TImage> to(copy, copy->GetLargestPossibleRegion());
  for (; !to.IsAtEnd(); ++to, ++from)
    to.Set(damaged(to.GetIndex()) ? value : from.Get());
  return copy;
}

/** Unit cube [0,1]^3 (scaled, shifted) split into six positively oriented tetrahedra around the diagonal 0-7
 * (Kuhn subdivision); vertex i is at ((i & 1), (i >> 1) & 1, (i >> 2) & 1). */
inline ModelType::Pointer
MakeCube(double size = 1.0, double shift = 0.0)
{
  std::vector<PointType> points;
  for (unsigned int i = 0; i < 8; ++i)
  {
    PointType p;
    p[0] = shift + size * (i & 1);
    p[1] = shift + size * ((i >> 1) & 1);
    p[2] = shift + size * ((i >> 2) & 1);
    points.push_back(p);
  }
  auto model = ModelType::New();
  model->SetGeometry(
    points, { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 }, { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } });
  return model;
}

/** n^3 grid-aligned cubes of edge h (in mm) from the origin, each split into 6 (Kuhn) or 5 tetrahedra. */
inline ModelType::Pointer
CubeBlock(unsigned int n, double h, bool fiveTets, double shift = 0.0)
{
  std::vector<ModelType::PointType>               points;
  std::vector<ModelType::TetrahedronConnectivity> tets;
  const auto id = [n](unsigned int i, unsigned int j, unsigned int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (unsigned int k = 0; k <= n; ++k)
    for (unsigned int j = 0; j <= n; ++j)
      for (unsigned int i = 0; i <= n; ++i)
      {
        ModelType::PointType p;
        p[0] = shift + h * i;
        p[1] = shift + h * j;
        p[2] = shift + h * k;
        points.push_back(p);
      }
  static constexpr unsigned int kuhn[6][4] = { { 0, 1, 3, 7 }, { 0, 3, 2, 7 }, { 0, 2, 6, 7 },
                                               { 0, 6, 4, 7 }, { 0, 4, 5, 7 }, { 0, 5, 1, 7 } };
  // Five tetrahedra: four corners and the central one; alternate the two mirror images for conformity.
  static constexpr unsigned int fiveA[5][4] = {
    { 0, 1, 2, 4 }, { 1, 3, 2, 7 }, { 1, 4, 5, 7 }, { 2, 6, 4, 7 }, { 1, 2, 4, 7 }
  };
  static constexpr unsigned int fiveB[5][4] = {
    { 1, 0, 3, 5 }, { 0, 2, 3, 6 }, { 0, 4, 5, 6 }, { 3, 7, 5, 6 }, { 0, 3, 5, 6 }
  };
  for (unsigned int k = 0; k < n; ++k)
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
      {
        itk::IdentifierType c[8];
        for (unsigned int v = 0; v < 8; ++v)
        {
          c[v] = id(i + (v & 1), j + ((v >> 1) & 1), k + ((v >> 2) & 1));
        }
        const bool   parity = (i + j + k) % 2 == 0;
        const auto * table = fiveTets ? (parity ? fiveA : fiveB) : kuhn;
        for (unsigned int t = 0; t < (fiveTets ? 5u : 6u); ++t)
        {
          ModelType::TetrahedronConnectivity tet{ c[table[t][0]], c[table[t][1]], c[table[t][2]], c[table[t][3]] };
          if (itk::TetrahedronGeometry::SignedVolume(points[tet[0]], points[tet[1]], points[tet[2]], points[tet[3]]) <
              0)
          {
            std::swap(tet[1], tet[2]);
          }
          tets.push_back(tet);
        }
      }
  auto model = ModelType::New();
  model->SetGeometry(points, tets);
  model->InitializeStandardAttributes();
  return model;
}

/** A slab 30 x 30 mm wide and 6 mm thick (z from -3 to 3), centred at 0: CubeBlock(6, 5) flattened along z. */
inline ModelType::Pointer
Slab()
{
  auto model = CubeBlock(6, 5.0, false, -15.0);
  for (itk::IdentifierType v = 0; v < model->GetNumberOfPoints(); ++v)
  {
    auto p = model->GetPoint(v);
    p[2] *= 0.2;
    model->SetPoint(v, p);
  }
  return model;
}

/** A scratch file path in the test's working directory. */
inline std::string
ScratchPath(const std::string & name)
{
  const std::string dir = itksys::SystemTools::GetCurrentWorkingDirectory() + "/dbm-test-output";
  itksys::SystemTools::MakeDirectory(dir);
  return dir + "/" + name;
}

/** Counts how often a process object runs (its StartEvents). */
class RunCounter
{
public:
  explicit RunCounter(itk::Object * object)
    : m_Command(itk::CStyleCommand::New())
  {
    m_Command->SetClientData(&m_Runs);
    m_Command->SetCallback(
      [](itk::Object *, const itk::EventObject &, void * runs) { ++*static_cast<unsigned int *>(runs); });
    object->AddObserver(itk::StartEvent(), m_Command);
  }
  RunCounter(const RunCounter &) = delete; // the command holds the counter's address
  RunCounter &
  operator=(const RunCounter &) = delete;

  unsigned int
  Runs() const
  {
    return m_Runs;
  }

private:
  unsigned int                m_Runs = 0;
  itk::CStyleCommand::Pointer m_Command;
};

/** The progress of a process object at each of its ProgressEvents. */
class ProgressRecorder
{
public:
  explicit ProgressRecorder(itk::ProcessObject * object)
    : m_Command(itk::CStyleCommand::New())
  {
    m_Command->SetClientData(&m_Values);
    m_Command->SetCallback([](itk::Object * caller, const itk::EventObject &, void * values) {
      static_cast<std::vector<float> *>(values)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
    });
    object->AddObserver(itk::ProgressEvent(), m_Command);
  }
  ProgressRecorder(const ProgressRecorder &) = delete; // the command holds the vector's address
  ProgressRecorder &
  operator=(const ProgressRecorder &) = delete;

  const std::vector<float> &
  Values() const
  {
    return m_Values;
  }

private:
  std::vector<float>          m_Values;
  itk::CStyleCommand::Pointer m_Command;
};

/** A stage that takes any data object as input 0, as a wrapped or derived caller can (to test that a plain
 * itk::Mesh where a model belongs is named in the error). */
template <typename TFilter>
class AnyInput : public TFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(AnyInput);
  using Self = AnyInput;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(AnyInput, TFilter);
  void
  SetAnyInput(itk::DataObject * input)
  {
    this->SetNthInput(0, input);
  }

protected:
  AnyInput() = default;
  ~AnyInput() override = default;
};

/** Description of the exception of type E (by default any itk::ExceptionObject) that f throws, or "" when f
 * completes; an exception of another type propagates (so ExceptionText<itk::ProcessAborted> fails a test whose
 * run stopped for another reason). */
template <typename E = itk::ExceptionObject, typename F>
std::string
ExceptionText(F && f)
{
  try
  {
    f();
  }
  catch (const E & e)
  {
    return e.GetDescription();
  }
  return "";
}
} // namespace dbm_test

#endif
