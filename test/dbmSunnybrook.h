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
#ifndef dbmSunnybrook_h
#define dbmSunnybrook_h

// The two Sunnybrook cine MRI patients in ../shared/data/sunnybrook (when present) and their expert contours,
// for the tests that check the module on real hearts: the study as read by CineImageSeriesReader, and per
// (slice, phase) of the reader the expert endocardial and epicardial polygons in pixel coordinates.

#include "itkCineImageSeriesReader.h"
#include "itkGDCMImageIO.h"

#include "itksys/SystemTools.hxx"

#include <array>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dbm_sunnybrook
{
using SequenceType = itk::Image<float, 4>;
using Polygon = std::vector<std::array<double, 2>>; // (column, row) pixel coordinates

struct Patient
{
  std::string                                              Name;
  unsigned int                                             EndDiastolicPhase;
  unsigned int                                             EndSystolicPhase;
  double                                                   EndDiastolicVolume; // mL, the README's disc sums
  double                                                   EndSystolicVolume;
  double                                                   EjectionFraction; // percent
  SequenceType::Pointer                                    Sequence;
  std::map<std::pair<unsigned int, unsigned int>, Polygon> Endocardium; // (slice, phase) of the reader
  std::map<std::pair<unsigned int, unsigned int>, Polygon> Epicardium;
};

inline std::string
Root()
{
  return std::string(DBM_SHARED_DATA_DIR) + "/sunnybrook";
}

inline bool
Available()
{
  return itksys::SystemTools::FileIsDirectory(Root());
}

inline Polygon
ReadPolygon(const std::string & file)
{
  Polygon       polygon;
  std::ifstream in(file);
  double        x, y;
  while (in >> x >> y)
  {
    polygon.push_back({ { x, y } });
  }
  return polygon;
}

/** The patient's study and contours; the contour files are named after the InstanceNumber of their image. */
inline Patient
Load(const std::string & name)
{
  static const std::map<std::string, std::array<double, 5>> reference = {
    { "SCD0000101", { { 18, 7, 191.3, 141.3, 26.2 } } }, { "SCD0000201", { { 19, 6, 241.9, 180.3, 25.5 } } }
  };
  Patient p;
  p.Name = name;
  const auto & r = reference.at(name);
  p.EndDiastolicPhase = static_cast<unsigned int>(r[0]);
  p.EndSystolicPhase = static_cast<unsigned int>(r[1]);
  p.EndDiastolicVolume = r[2];
  p.EndSystolicVolume = r[3];
  p.EjectionFraction = r[4];
  auto reader = itk::CineImageSeriesReader<SequenceType>::New();
  reader->SetDirectory(Root() + "/" + name + "/dicom");
  reader->Update();
  p.Sequence = reader->GetOutput();
  p.Sequence->DisconnectPipeline();
  const auto & index = reader->GetStudyIndex();
  for (unsigned int k = 0; k < index.GetNumberOfSlices(); ++k)
  {
    for (unsigned int t = 0; t < index.GetNumberOfPhases(); ++t)
    {
      auto io = itk::GDCMImageIO::New();
      io->SetFileName(index.Files[k][t]);
      io->ReadImageInformation();
      std::string instance;
      io->GetValueFromTag("0020|0013", instance);
      char       number[8];
      char *     end = nullptr;
      const long n = std::strtol(instance.c_str(), &end, 10);
      if (end == instance.c_str() || n < 0 || n > 9999)
      {
        itkGenericExceptionMacro("InstanceNumber '" << instance << "' of " << index.Files[k][t] << " is not a number");
      }
      std::snprintf(number, sizeof(number), "%04ld", n);
      const std::string stem = Root() + "/" + name + "/%s/IM-0001-" + number + "-%s-manual.txt";
      char              path[1024];
      std::snprintf(path, sizeof(path), stem.c_str(), "i-contours", "icontour");
      if (itksys::SystemTools::FileExists(path))
      {
        p.Endocardium[{ k, t }] = ReadPolygon(path);
      }
      std::snprintf(path, sizeof(path), stem.c_str(), "o-contours", "ocontour");
      if (itksys::SystemTools::FileExists(path))
      {
        p.Epicardium[{ k, t }] = ReadPolygon(path);
      }
    }
  }
  return p;
}

/** Whether pixel (x, y) lies inside the polygon (even-odd rule). */
inline bool
Inside(const Polygon & polygon, double x, double y)
{
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
  {
    const double xi = polygon[i][0], yi = polygon[i][1], xj = polygon[j][0], yj = polygon[j][1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi)
    {
      inside = !inside;
    }
  }
  return inside;
}

/** Area (pixels) and centroid (pixel coordinates) of a polygon, by the shoelace formula. */
inline std::array<double, 3>
AreaAndCentroid(const Polygon & polygon)
{
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++)
  {
    const double cross = polygon[j][0] * polygon[i][1] - polygon[i][0] * polygon[j][1];
    a += cross;
    cx += (polygon[j][0] + polygon[i][0]) * cross;
    cy += (polygon[j][1] + polygon[i][1]) * cross;
  }
  return { { std::abs(a) / 2.0, cx / (3.0 * a), cy / (3.0 * a) } };
}

/** Physical point of a pixel position of slice k. */
inline itk::Point<double, 3>
Physical(const SequenceType * sequence, double x, double y, double k)
{
  itk::ContinuousIndex<double, 4> index;
  index[0] = x;
  index[1] = y;
  index[2] = k;
  index[3] = 0;
  SequenceType::PointType p;
  sequence->TransformContinuousIndexToPhysicalPoint(index, p);
  itk::Point<double, 3> q;
  for (unsigned int i = 0; i < 3; ++i)
  {
    q[i] = p[i];
  }
  return q;
}
} // namespace dbm_sunnybrook

#endif
