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
#include "itkVTKFileScreening.h"

#include <vtkInformationDoubleKey.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationIdTypeKey.h>
#include <vtkInformationIntegerKey.h>
#include <vtkInformationIntegerVectorKey.h>
#include <vtkInformationKeyLookup.h>
#include <vtkInformationStringKey.h>
#include <vtkInformationStringVectorKey.h>
#include <vtkInformationUnsignedLongKey.h>
#include <vtkLZ4DataCompressor.h>
#include <vtkLZMADataCompressor.h>
#include <vtkSmartPointer.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <vector>

namespace itk
{
namespace VTKFileScreening
{
namespace
{
using Int = std::int64_t;

// Counts above this are refused before any multiplication, so that count * components * size cannot overflow.
constexpr Int MaximumCount = Int{ 1 } << 40;

std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool
IsSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Strict decimal integer: optional '-', 1 to 18 digits, nothing else.
bool
ParseInteger(const std::string & token, Int & value)
{
  std::size_t i = 0;
  const bool  negative = !token.empty() && token[0] == '-';
  if (negative)
  {
    ++i;
  }
  if (i == token.size() || token.size() - i > 18)
  {
    return false;
  }
  Int v = 0;
  for (; i < token.size(); ++i)
  {
    if (token[i] < '0' || token[i] > '9')
    {
      return false;
    }
    v = 10 * v + (token[i] - '0');
  }
  value = negative ? -v : v;
  return true;
}

// A number as operator>> reads it whole: strtod also takes hexadecimal, "inf" and "nan", which it does not.
bool
IsPlainNumber(const std::string & token)
{
  if (token.empty() || token.find_first_not_of("0123456789+-.eE") != std::string::npos)
  {
    return false;
  }
  char *       end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

// The whitespace-separated words of a line.
std::vector<std::string>
Words(const std::string & line)
{
  std::vector<std::string> words;
  std::size_t              i = 0;
  while (i < line.size())
  {
    while (i < line.size() && IsSpace(line[i]))
    {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i]))
    {
      ++i;
    }
    if (i > start)
    {
      words.push_back(line.substr(start, i - start));
    }
  }
  return words;
}

// Text from a file for a message: at most 40 bytes, other bytes than printable ASCII as '?'.
std::string
Printable(const std::string & text)
{
  std::string out = text.substr(0, 40);
  std::replace_if(
    out.begin(), out.end(), [](char c) { return c < 0x20 || c > 0x7e; }, '?');
  return out;
}

// Bytes per value of a legacy VTK data type in BINARY files (big-endian); 0 for "bit", -1 if unknown.
Int
LegacyTypeSize(const std::string & type)
{
  static const std::map<std::string, Int> sizes = {
    { "bit", 0 },          { "unsigned_char", 1 }, { "char", 1 },      { "signed_char", 1 },   { "unsigned_short", 2 },
    { "short", 2 },        { "unsigned_int", 4 },  { "int", 4 },       { "unsigned_long", 8 }, { "long", 8 },
    { "float", 4 },        { "double", 8 },        { "vtkidtype", 4 }, { "vtktypeint64", 8 },  { "vtktypeuint64", 8 },
    { "vtktypeint32", 4 }, { "vtktypeuint32", 4 }
  };
  const auto it = sizes.find(Lower(type));
  return it == sizes.end() ? -1 : it->second;
}

// The first cell whose point count (the step from `start`, then between consecutive cell ends) is outside
// 1..MaximumPointsPerCell, or ends.size() when every one is within: the rule of both formats' cell offsets.
std::size_t
FirstBadCellEnd(const std::vector<Int> & ends, std::size_t first, Int start)
{
  Int previous = start;
  for (std::size_t c = first; c < ends.size(); ++c)
  {
    const Int n = ends[c] - previous;
    if (n < 1 || n > MaximumPointsPerCell)
    {
      return c;
    }
    previous = ends[c];
  }
  return ends.size();
}

class LegacyScanner
{
public:
  LegacyScanner(const std::string & bytes, const std::string & fileName)
    : m_Bytes(bytes)
    , m_FileName(fileName)
  {}

  void
  Run()
  {
    const std::string version = this->Line();
    const std::string magic = "# vtk DataFile Version";
    if (version.compare(0, magic.size(), magic) != 0)
    {
      this->Fail("not a legacy VTK file: its first line is '" + version.substr(0, 80) + "', not '" + magic + " X.Y'");
    }
    // Exactly "X.Y": VTK reads the version with sscanf, and on anything else falls back to the old cell layout
    // while the file may hold the new one.
    // Trimmed at both ends only: "Version0 5.1" is not 5.1 to VTK's sscanf.
    std::string       number = version.substr(magic.size());
    const std::size_t begin = number.find_first_not_of(" \t\r");
    const std::size_t end = number.find_last_not_of(" \t\r");
    number = begin == std::string::npos ? std::string() : number.substr(begin, end - begin + 1);
    const std::size_t dot = number.find('.');
    Int               major = 0;
    Int               minor = 0;
    if (dot == std::string::npos || !ParseInteger(number.substr(0, dot), major) ||
        !ParseInteger(number.substr(dot + 1), minor) || major < 1 || minor < 0)
    {
      this->Fail("unreadable version in '" + version.substr(0, 80) + "' (expected X.Y)");
    }
    if (major > 5 || (major == 5 && minor != 1))
    {
      this->Fail("legacy VTK version " + number + " is not supported (up to 4.2, and 5.1)");
    }
    m_NewCellLayout = major == 5;
    (void)this->Line(); // title
    std::string format = this->Line();
    format.erase(std::remove_if(format.begin(), format.end(), IsSpace), format.end());
    format = Lower(format);
    if (format != "ascii" && format != "binary")
    {
      this->Fail("third line is '" + format + "'; a legacy VTK file says ASCII or BINARY there");
    }
    m_Binary = format == "binary";
    if (Lower(this->Required("DATASET")) != "dataset")
    {
      this->Fail("expected DATASET after the header");
    }
    const std::string dataset = this->Required("the dataset type");
    if (Lower(dataset) != "unstructured_grid")
    {
      this->Fail("holds a " + dataset + " dataset, not an UNSTRUCTURED_GRID");
    }
    std::string keyword;
    while (this->Token(keyword))
    {
      this->Section(Lower(keyword));
    }
  }

private:
  [[noreturn]] void
  Fail(const std::string & message) const
  {
    itkGenericExceptionMacro("'" << m_FileName << "': " << message << " (at byte " << m_Position << ")");
  }

  Int
  Remaining() const
  {
    return static_cast<Int>(m_Bytes.size() - m_Position);
  }

  std::string
  Line()
  {
    std::size_t end = m_Bytes.find('\n', m_Position);
    if (end == std::string::npos)
    {
      end = m_Bytes.size();
    }
    std::string line = m_Bytes.substr(m_Position, end - m_Position);
    m_Position = std::min(end + 1, m_Bytes.size());
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    return line;
  }

  bool
  Token(std::string & token)
  {
    while (m_Position < m_Bytes.size() && IsSpace(m_Bytes[m_Position]))
    {
      ++m_Position;
    }
    const std::size_t start = m_Position;
    while (m_Position < m_Bytes.size() && !IsSpace(m_Bytes[m_Position]))
    {
      ++m_Position;
    }
    token = m_Bytes.substr(start, m_Position - start);
    return !token.empty();
  }

  std::string
  Peek()
  {
    const std::size_t saved = m_Position;
    std::string       token;
    this->Token(token);
    m_Position = saved;
    return Lower(token);
  }

  std::string
  Required(const std::string & what)
  {
    std::string token;
    if (!this->Token(token))
    {
      this->Fail("the file ends where " + what + " was expected");
    }
    return token;
  }

  Int
  Count(const std::string & what, Int maximum = MaximumCount)
  {
    const std::string token = this->Required(what);
    Int               value = -1;
    if (!ParseInteger(token, value) || value < 0)
    {
      this->Fail(what + " is '" + token + "', not a count");
    }
    if (value > maximum)
    {
      this->Fail(what + " is " + std::to_string(value) + ", more than the " + std::to_string(maximum) + " accepted");
    }
    return value;
  }

  // Binary data start after the rest of the line that declared them.
  void
  EndOfDeclaration()
  {
    if (m_Binary)
    {
      (void)this->Line();
    }
  }

  Int
  CheckedTypeSize(const std::string & type, const std::string & what)
  {
    const Int size = LegacyTypeSize(type);
    if (size < 0)
    {
      this->Fail(what + " has the data type '" + type +
                 "', which the model reader does not accept (numeric types only)");
    }
    return size;
  }

  void
  SkipValues(Int count, const std::string & type, const std::string & what)
  {
    const Int size = this->CheckedTypeSize(type, what);
    this->EndOfDeclaration();
    if (m_Binary)
    {
      const Int bytes = size == 0 ? (count + 7) / 8 : count * size;
      if (bytes > this->Remaining())
      {
        this->Fail(what + " declares " + std::to_string(count) + " values (" + std::to_string(bytes) +
                   " bytes), but only " + std::to_string(this->Remaining()) + " bytes follow");
      }
      m_Position += static_cast<std::size_t>(bytes);
      return;
    }
    // Every ASCII value takes at least one character and one separator.
    if (count > 0 && 2 * count - 1 > this->Remaining())
    {
      this->Fail(what + " declares " + std::to_string(count) + " values, but only " +
                 std::to_string(this->Remaining()) + " bytes follow");
    }
    std::string token;
    for (Int i = 0; i < count; ++i)
    {
      if (!this->Token(token))
      {
        this->Fail(what + " declares " + std::to_string(count) + " values, but the file ends after " +
                   std::to_string(i));
      }
      // VTK reads ASCII values with operator>>, which stops inside a token such as "0CELL_TYPES" and then
      // misreads the rest of the file.
      if (!IsPlainNumber(token))
      {
        this->Fail(what + " value " + std::to_string(i) + " is '" + token.substr(0, 40) + "', not a finite number");
      }
    }
  }

  std::vector<Int>
  ReadIntegers(Int count, const std::string & type, const std::string & what)
  {
    const Int size = this->CheckedTypeSize(type, what);
    if (size == 0 || Lower(type) == "float" || Lower(type) == "double")
    {
      this->Fail(what + " has the data type '" + type + "'; cell data are integers");
    }
    this->EndOfDeclaration();
    // Binary values are exactly `size` bytes each; ASCII ones at least a character and a separator.
    if ((m_Binary && count * size > this->Remaining()) || (!m_Binary && count > 0 && 2 * count - 1 > this->Remaining()))
    {
      this->Fail(what + " declares " + std::to_string(count) + " values, but only " +
                 std::to_string(this->Remaining()) + " bytes follow");
    }
    std::vector<Int> values(static_cast<std::size_t>(count));
    const bool       isUnsigned =
      Lower(type).find("unsigned") != std::string::npos || Lower(type).find("uint") != std::string::npos;
    for (Int i = 0; i < count; ++i)
    {
      if (m_Binary)
      {
        std::uint64_t v = 0;
        for (Int b = 0; b < size; ++b)
        {
          v = (v << 8) | static_cast<unsigned char>(m_Bytes[m_Position++]);
        }
        if (!isUnsigned && size < 8 && (v >> (8 * size - 1)) != 0)
        {
          v |= ~std::uint64_t{ 0 } << (8 * size); // sign extension
        }
        if (isUnsigned && size == 8 && v > static_cast<std::uint64_t>(MaximumCount))
        {
          values[static_cast<std::size_t>(i)] = -1;
          continue;
        }
        values[static_cast<std::size_t>(i)] = static_cast<Int>(v);
      }
      else
      {
        std::string token;
        if (!this->Token(token))
        {
          this->Fail(what + " declares " + std::to_string(count) + " values, but the file ends after " +
                     std::to_string(i));
        }
        if (!ParseInteger(token, values[static_cast<std::size_t>(i)]))
        {
          this->Fail(what + " value " + std::to_string(i) + " is '" + token.substr(0, 40) + "', not an integer");
        }
      }
    }
    return values;
  }

  void
  CheckPointIds(const std::vector<Int> & ids, std::size_t begin, std::size_t end, Int cell)
  {
    for (std::size_t k = begin; k < end; ++k)
    {
      if (ids[k] < 0 || (m_Points >= 0 && ids[k] >= m_Points))
      {
        this->Fail("cell " + std::to_string(cell) + " refers to point " + std::to_string(ids[k]) +
                   ", but the file has " + std::to_string(std::max<Int>(m_Points, 0)) + " points");
      }
    }
  }

  void
  Cells()
  {
    if (m_Cells >= 0)
    {
      this->Fail("a second CELLS section");
    }
    if (!m_NewCellLayout)
    {
      const Int              cells = this->Count("the CELLS count");
      const Int              size = this->Count("the CELLS size");
      const std::vector<Int> values = this->ReadIntegers(size, "int", "CELLS");
      std::size_t            position = 0;
      for (Int c = 0; c < cells; ++c)
      {
        if (position >= values.size())
        {
          this->Fail("CELLS declares " + std::to_string(cells) + " cells in " + std::to_string(size) +
                     " values, but cell " + std::to_string(c) + " starts past them");
        }
        const Int n = values[position];
        if (n < 1 || n > MaximumPointsPerCell)
        {
          this->Fail("cell " + std::to_string(c) + " declares " + std::to_string(n) + " points (1 to " +
                     std::to_string(MaximumPointsPerCell) + " accepted; a tetrahedron has 4)");
        }
        if (position + 1 + static_cast<std::size_t>(n) > values.size())
        {
          this->Fail("cell " + std::to_string(c) + " runs past the CELLS size " + std::to_string(size));
        }
        this->CheckPointIds(values, position + 1, position + 1 + static_cast<std::size_t>(n), c);
        position += 1 + static_cast<std::size_t>(n);
      }
      if (position != values.size())
      {
        this->Fail("CELLS size is " + std::to_string(size) + ", but its " + std::to_string(cells) + " cells use " +
                   std::to_string(position) + " values");
      }
      m_Cells = cells;
      return;
    }
    const Int offsetCount = this->Count("the CELLS offsets count");
    const Int connectivityCount = this->Count("the CELLS connectivity count");
    if (Lower(this->Required("OFFSETS")) != "offsets")
    {
      this->Fail("expected OFFSETS after CELLS in a version 5 file");
    }
    const std::vector<Int> offsets = this->ReadIntegers(offsetCount, this->Required("the OFFSETS type"), "OFFSETS");
    this->OptionalMetadata(1, "OFFSETS");
    if (Lower(this->Required("CONNECTIVITY")) != "connectivity")
    {
      this->Fail("expected CONNECTIVITY after OFFSETS");
    }
    const std::vector<Int> connectivity =
      this->ReadIntegers(connectivityCount, this->Required("the CONNECTIVITY type"), "CONNECTIVITY");
    this->OptionalMetadata(1, "CONNECTIVITY");
    if (!offsets.empty() && offsets.front() != 0)
    {
      this->Fail("OFFSETS starts at " + std::to_string(offsets.front()) + ", not 0");
    }
    const std::size_t bad = offsets.empty() ? 0 : FirstBadCellEnd(offsets, 1, offsets.front());
    if (bad < offsets.size())
    {
      this->Fail("OFFSETS goes from " + std::to_string(offsets[bad - 1]) + " to " + std::to_string(offsets[bad]) +
                 " at cell " + std::to_string(bad - 1) + " (offsets must increase by 1 to " +
                 std::to_string(MaximumPointsPerCell) + ")");
    }
    for (std::size_t c = 1; c < offsets.size(); ++c)
    {
      if (offsets[c] > connectivityCount)
      {
        this->Fail("OFFSETS value " + std::to_string(offsets[c]) + " is past the " + std::to_string(connectivityCount) +
                   " CONNECTIVITY values");
      }
      this->CheckPointIds(connectivity,
                          static_cast<std::size_t>(offsets[c - 1]),
                          static_cast<std::size_t>(offsets[c]),
                          static_cast<Int>(c - 1));
    }
    const Int last = offsets.empty() ? 0 : offsets.back();
    if (last != connectivityCount)
    {
      this->Fail("the last offset is " + std::to_string(last) + ", but CONNECTIVITY has " +
                 std::to_string(connectivityCount) + " values");
    }
    m_Cells = offsets.empty() ? 0 : offsetCount - 1;
  }

  // One line as VTK's ReadLine sees it. Lines VTK would see differently from a byte scan are refused: a NUL
  // ends VTK's C string (a line starting with one is blank to it), a carriage return is kept, and lines of
  // 255 bytes or more are cut.
  std::string
  MetadataLine(const std::string & what)
  {
    const std::size_t start = m_Position;
    std::size_t       end = m_Bytes.find('\n', start);
    if (end == std::string::npos)
    {
      end = m_Bytes.size();
    }
    const std::string line = m_Bytes.substr(start, end - start);
    if (line.size() >= 255)
    {
      this->Fail("a METADATA line of " + what + " is " + std::to_string(line.size()) +
                 " bytes long (VTK reads up to 254)");
    }
    for (const char c : { '\0', '\r' })
    {
      if (line.find(c) != std::string::npos)
      {
        this->Fail("a METADATA line of " + what + " holds a " + (c == '\0' ? "NUL byte" : "carriage return"));
      }
    }
    m_Position = std::min(end + 1, m_Bytes.size());
    return line;
  }

  // After an array's values VTK's ReadArray skips spaces and newlines and takes the array to have metadata when
  // the line there (or the bytes right after binary values) starts with "metadata" in any case. It never
  // returns from a run of 256 spaces. Whatever looks like METADATA but would not be read as such is refused,
  // so that the screening and VTK see the same sections.
  void
  OptionalMetadata(Int components, const std::string & what)
  {
    std::size_t lineStart = m_Position; // where VTK peeks
    std::size_t p = m_Position;
    for (;;)
    {
      std::size_t spaces = 0;
      while (p + spaces < m_Bytes.size() && m_Bytes[p + spaces] == ' ')
      {
        ++spaces;
      }
      if (spaces >= 256)
      {
        this->Fail("a run of " + std::to_string(spaces) + " spaces follows " + what +
                   "; VTK 9.1 never finishes reading it");
      }
      p += spaces;
      if (p >= m_Bytes.size() || m_Bytes[p] != '\n')
      {
        break;
      }
      lineStart = ++p;
    }
    while (p < m_Bytes.size() && IsSpace(m_Bytes[p]))
    {
      ++p;
    }
    if (Lower(m_Bytes.substr(p, 8)) != "metadata")
    {
      return;
    }
    if (p != lineStart)
    {
      this->Fail("the METADATA after " + what +
                 " does not start its line, or follows a tab or carriage return, so VTK would not read it");
    }
    m_Position = p + 8;
    if (!this->MetadataLine(what).empty())
    {
      this->Fail("the METADATA line of " + what + " holds more than METADATA");
    }
    this->Metadata(components, what);
  }

  // VTK writes a METADATA block as COMPONENT_NAMES (one line per component) and INFORMATION blocks, ended by an
  // empty line, and reads as many lines for each as their content says. Only what VTK writes is accepted.
  void
  Metadata(Int components, const std::string & what)
  {
    while (m_Position < m_Bytes.size())
    {
      const std::string line = this->MetadataLine(what);
      if (line.empty())
      {
        return;
      }
      const std::vector<std::string> words = Words(line);
      const std::string              first = Lower(words.empty() ? std::string() : words[0]);
      if (first == "component_names" && words.size() == 1)
      {
        for (Int c = 0; c < components; ++c)
        {
          if (m_Position >= m_Bytes.size())
          {
            this->Fail("the file ends in the COMPONENT_NAMES of " + what + ", after " + std::to_string(c) + " of its " +
                       std::to_string(components) + " names");
          }
          (void)this->MetadataLine(what);
        }
        continue;
      }
      Int keys = -1;
      if (first != "information" || words.size() != 2 || !ParseInteger(words[1], keys) || keys < 0 || keys > (1 << 16))
      {
        this->Fail("a METADATA line of " + what + " is '" + Printable(line) +
                   "', neither COMPONENT_NAMES nor INFORMATION and a key count");
      }
      for (Int k = 0; k < keys; ++k)
      {
        this->InformationKey(k, keys, what);
      }
    }
  }

  // One NAME ... LOCATION ... line and the DATA lines VTK reads for that key's type.
  void
  InformationKey(Int k, Int keys, const std::string & what)
  {
    const std::string where =
      "INFORMATION key " + std::to_string(k) + " of " + std::to_string(keys) + " (" + what + ")";
    const std::vector<std::string> name = Words(this->MetadataLine(what));
    if (name.size() != 4 || name[0] != "NAME" || name[2] != "LOCATION")
    {
      this->Fail(where + " is not a 'NAME <name> LOCATION <location>' line");
    }
    vtkInformationKey * key = vtkInformationKeyLookup::Find(name[1], name[3]);
    if (key == nullptr)
    {
      this->Fail(where + " is " + Printable(name[3]) + "::" + Printable(name[1]) + ", not a key VTK knows");
    }
    const std::vector<std::string> data = Words(this->MetadataLine(what));
    // operator>> must read every value whole, or VTK's stream fails and it reads a different number of lines.
    const bool integral = vtkInformationIntegerKey::SafeDownCast(key) != nullptr ||
                          vtkInformationIdTypeKey::SafeDownCast(key) != nullptr ||
                          vtkInformationUnsignedLongKey::SafeDownCast(key) != nullptr ||
                          vtkInformationIntegerVectorKey::SafeDownCast(key) != nullptr;
    const auto value = [integral](const std::string & word) {
      Int v = 0;
      return integral
               ? ParseInteger(word, v) && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()
               : IsPlainNumber(word);
    };
    const bool values = data.size() >= 2 && std::all_of(data.begin() + 1, data.end(), value);
    Int        length = -1;
    bool       good = !data.empty() && data[0] == "DATA";
    if (vtkInformationDoubleKey::SafeDownCast(key) != nullptr ||
        vtkInformationIntegerKey::SafeDownCast(key) != nullptr ||
        vtkInformationIdTypeKey::SafeDownCast(key) != nullptr ||
        vtkInformationUnsignedLongKey::SafeDownCast(key) != nullptr)
    {
      good = good && data.size() == 2 && values;
    }
    else if (vtkInformationDoubleVectorKey::SafeDownCast(key) != nullptr ||
             vtkInformationIntegerVectorKey::SafeDownCast(key) != nullptr)
    {
      // VTK leaves the rest of an empty vector's line for the next key, so a zero length is refused.
      good = good && values && ParseInteger(data[1], length) && length > 0 &&
             data.size() == 2 + static_cast<std::size_t>(length);
    }
    else if (vtkInformationStringKey::SafeDownCast(key) != nullptr)
    {
      good = good && data.size() == 2;
    }
    else if (vtkInformationStringVectorKey::SafeDownCast(key) != nullptr)
    {
      good = good && data.size() == 2 && ParseInteger(data[1], length) && length >= 0 && length <= (1 << 16);
      for (Int i = 0; good && i < length; ++i)
      {
        if (m_Position >= m_Bytes.size())
        {
          this->Fail("the file ends in the strings of " + where);
        }
        (void)this->MetadataLine(what);
      }
    }
    else
    {
      this->Fail(where + " is " + Printable(name[1]) + ", a " + key->GetClassName() + ", which VTK cannot read");
    }
    if (!good)
    {
      this->Fail(where + " (" + Printable(name[1]) + ") is not followed by a DATA line that VTK reads for it");
    }
  }

  void
  NewArrayName(const std::string & name)
  {
    if (m_Section == 0)
    {
      return; // dataset field data
    }
    if (!m_Names.insert(name).second)
    {
      this->Fail(std::string(m_Section == 1 ? "POINT_DATA" : "CELL_DATA") + " has two arrays named '" + name + "'");
    }
  }

  void
  Field()
  {
    const std::string name = this->Required("the FIELD name");
    const Int         arrays = this->Count("the FIELD '" + name + "' array count", 1 << 20);
    for (Int a = 0; a < arrays; ++a)
    {
      const std::string arrayName = this->Required("a FIELD array name");
      if (arrayName == "NULL_ARRAY")
      {
        continue;
      }
      const Int components = this->Count("the component count of '" + arrayName + "'", MaximumComponents);
      if (components < 1)
      {
        this->Fail("array '" + arrayName + "' has 0 components");
      }
      const Int tuples = this->Count("the tuple count of '" + arrayName + "'");
      if (m_Section != 0 && tuples != m_SectionTuples)
      {
        this->Fail("array '" + arrayName + "' has " + std::to_string(tuples) + " tuples, but its section has " +
                   std::to_string(m_SectionTuples));
      }
      this->NewArrayName(arrayName);
      this->SkipValues(
        tuples * components, this->Required("the type of '" + arrayName + "'"), "array '" + arrayName + "'");
      this->OptionalMetadata(components, "array '" + arrayName + "'");
    }
  }

  void
  Attribute(const std::string & keyword)
  {
    if (m_Section == 0)
    {
      this->Fail("'" + keyword + "' outside POINT_DATA or CELL_DATA");
    }
    const std::string name = this->Required("the " + keyword + " name");
    this->NewArrayName(name);
    const Int n = m_SectionTuples;
    if (keyword == "scalars")
    {
      const std::string type = this->Required("the SCALARS type");
      std::string       rest = this->Line();
      Int               components = 1;
      rest.erase(std::remove_if(rest.begin(), rest.end(), IsSpace), rest.end());
      if (!rest.empty() && (!ParseInteger(rest, components) || components < 1 || components > MaximumComponents))
      {
        this->Fail("SCALARS '" + name + "' has the component count '" + rest + "'");
      }
      if (Lower(this->Required("LOOKUP_TABLE")) != "lookup_table")
      {
        this->Fail("SCALARS '" + name + "' is not followed by LOOKUP_TABLE");
      }
      (void)this->Required("the lookup table name");
      this->SkipValues(n * components, type, "SCALARS '" + name + "'");
      this->OptionalMetadata(components, "SCALARS '" + name + "'");
    }
    else if (keyword == "vectors" || keyword == "normals" || keyword == "tensors" || keyword == "tensors6")
    {
      const Int components = keyword == "tensors" ? 9 : (keyword == "tensors6" ? 6 : 3);
      this->SkipValues(n * components, this->Required("the type"), keyword + " '" + name + "'");
      this->OptionalMetadata(components, keyword + " '" + name + "'");
    }
    else if (keyword == "texture_coordinates")
    {
      const Int dimension = this->Count("the texture dimension", 3);
      this->SkipValues(n * dimension, this->Required("the type"), "TEXTURE_COORDINATES '" + name + "'");
      this->OptionalMetadata(dimension, "TEXTURE_COORDINATES '" + name + "'");
    }
    else if (keyword == "color_scalars")
    {
      const Int components = this->Count("the COLOR_SCALARS component count", MaximumComponents);
      this->SkipValues(n * components, m_Binary ? "unsigned_char" : "float", "COLOR_SCALARS '" + name + "'");
      this->OptionalMetadata(components, "COLOR_SCALARS '" + name + "'");
    }
    else if (keyword == "lookup_table")
    {
      const Int size = this->Count("the LOOKUP_TABLE size");
      this->SkipValues(4 * size, m_Binary ? "unsigned_char" : "float", "LOOKUP_TABLE '" + name + "'");
    }
    else // global_ids, pedigree_ids, edge_flags
    {
      this->SkipValues(n, this->Required("the type"), keyword + " '" + name + "'");
      this->OptionalMetadata(1, keyword + " '" + name + "'");
    }
  }

  void
  Section(const std::string & keyword)
  {
    if (keyword == "points")
    {
      if (m_Points >= 0)
      {
        this->Fail("a second POINTS section");
      }
      m_Points = this->Count("the POINTS count");
      this->SkipValues(3 * m_Points, this->Required("the POINTS type"), "POINTS");
      this->OptionalMetadata(3, "POINTS");
    }
    else if (keyword == "cells")
    {
      this->Cells();
    }
    else if (keyword == "cell_types")
    {
      const Int n = this->Count("the CELL_TYPES count");
      if (n != std::max<Int>(m_Cells, 0))
      {
        this->Fail("CELL_TYPES has " + std::to_string(n) + " entries, but CELLS has " +
                   std::to_string(std::max<Int>(m_Cells, 0)) + " cells");
      }
      this->SkipValues(n, "int", "CELL_TYPES");
    }
    else if (keyword == "point_data" || keyword == "cell_data")
    {
      const bool pointData = keyword == "point_data";
      const Int  n = this->Count(pointData ? "the POINT_DATA count" : "the CELL_DATA count");
      const Int  expected = std::max<Int>(pointData ? m_Points : m_Cells, 0);
      if (n != expected)
      {
        this->Fail((pointData ? "POINT_DATA is for " : "CELL_DATA is for ") + std::to_string(n) +
                   " tuples, but the file has " + std::to_string(expected) + (pointData ? " points" : " cells"));
      }
      const int section = pointData ? 1 : 2;
      if ((m_SeenSections & section) != 0)
      {
        this->Fail("a second " + Lower(keyword) + " section");
      }
      m_SeenSections |= section;
      m_Section = section;
      m_SectionTuples = n;
      m_Names.clear();
    }
    else if (keyword == "field")
    {
      this->Field();
    }
    else if (keyword == "scalars" || keyword == "vectors" || keyword == "normals" || keyword == "tensors" ||
             keyword == "tensors6" || keyword == "texture_coordinates" || keyword == "color_scalars" ||
             keyword == "lookup_table" || keyword == "global_ids" || keyword == "pedigree_ids" ||
             keyword == "edge_flags")
    {
      this->Attribute(keyword);
    }
    else
    {
      this->Fail("unknown section '" + keyword.substr(0, 40) + "'");
    }
  }

  const std::string &   m_Bytes;
  const std::string &   m_FileName;
  std::size_t           m_Position = 0;
  bool                  m_Binary = false;
  bool                  m_NewCellLayout = false;
  Int                   m_Points = -1;
  Int                   m_Cells = -1;
  int                   m_Section = 0; // 0 none, 1 point data, 2 cell data
  int                   m_SeenSections = 0;
  Int                   m_SectionTuples = 0;
  std::set<std::string> m_Names;
};

// The attributes of one XML start tag.
struct XMLTag
{
  std::string                        Name;
  std::map<std::string, std::string> Attributes;
  bool                               Closing = false;
  bool                               SelfClosing = false;
};

// One DataArray of a .vtu and where its data are.
struct XMLArray
{
  std::string Name;
  std::string Parent;
  std::string Format;
  std::string Type;
  Int         Offset = -1;
  std::size_t InlinePosition = 0;
  std::size_t Piece = 0;
  Int         Components = 1;
};

int
Base64Value(char c)
{
  if (c >= 'A' && c <= 'Z')
  {
    return c - 'A';
  }
  if (c >= 'a' && c <= 'z')
  {
    return c - 'a' + 26;
  }
  if (c >= '0' && c <= '9')
  {
    return c - '0' + 52;
  }
  if (c == '+')
  {
    return 62;
  }
  if (c == '/')
  {
    return 63;
  }
  return c == '=' ? 64 : -1;
}

// Decodes base64 from `start`, group by group as VTK's base64 stream does (a padded group ends one encoded
// segment, the next group starts the next one), until `maximum` bytes or the end of the run.
std::string
DecodeBase64(const std::string & text, std::size_t start, Int maximum)
{
  std::string out;
  std::size_t i = start;
  while (static_cast<Int>(out.size()) < maximum && i + 4 <= text.size())
  {
    int v[4];
    for (int k = 0; k < 4; ++k)
    {
      v[k] = Base64Value(text[i + static_cast<std::size_t>(k)]);
    }
    if (v[0] < 0 || v[0] == 64 || v[1] < 0 || v[1] == 64 || v[2] < 0 || v[3] < 0)
    {
      break;
    }
    out += static_cast<char>((v[0] << 2) | (v[1] >> 4));
    if (v[2] != 64)
    {
      out += static_cast<char>(((v[1] & 15) << 4) | (v[2] >> 2));
      if (v[3] != 64)
      {
        out += static_cast<char>(((v[2] & 3) << 6) | v[3]);
      }
    }
    i += 4;
  }
  return out;
}

// Bytes per value of a VTK XML data type name; 0 if unknown.
Int
XMLTypeSize(const std::string & type)
{
  static const std::map<std::string, Int> sizes = {
    { "Int8", 1 },  { "UInt8", 1 },  { "Char", 1 },  { "UChar", 1 },  { "Int16", 2 },   { "UInt16", 2 },
    { "Int32", 4 }, { "UInt32", 4 }, { "Int64", 8 }, { "UInt64", 8 }, { "Float32", 4 }, { "Float64", 8 }
  };
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

class XMLScanner
{
public:
  XMLScanner(const std::string & bytes, const std::string & fileName)
    : m_Bytes(bytes)
    , m_FileName(fileName)
  {}

  void
  Run()
  {
    XMLTag tag;
    bool   sawFile = false;
    while (this->NextTag(tag))
    {
      if (tag.Closing)
      {
        if (!m_Open.empty())
        {
          m_Open.pop_back();
        }
        continue;
      }
      if (tag.Name == "VTKFile")
      {
        sawFile = true;
        this->FileTag(tag);
      }
      else if (tag.Name == "AppendedData")
      {
        this->AppendedDataTag(tag);
        break; // raw bytes follow
      }
      else if (tag.Name == "Piece")
      {
        m_PiecePoints.push_back(this->CountAttribute(tag, "NumberOfPoints"));
        m_Points += m_PiecePoints.back();
        m_PieceCells.push_back(this->CountAttribute(tag, "NumberOfCells"));
        m_Cells += m_PieceCells.back();
      }
      else if (tag.Name == "PointData" || tag.Name == "CellData")
      {
        m_Names.clear();
      }
      else if (tag.Name == "DataArray")
      {
        this->DataArrayTag(tag);
      }
      if (!tag.SelfClosing)
      {
        m_Open.push_back(tag.Name);
      }
    }
    if (!sawFile)
    {
      this->Fail("no <VTKFile> element: not a VTK XML file");
    }
    // Each point takes 3 values and each cell at least its type, at least one byte each once decoded.
    const Int bound = static_cast<Int>(m_Bytes.size()) * (m_Compressed ? MaximumCompressionRatio : 1);
    if (3 * m_Points + m_Cells > bound)
    {
      this->Fail("declares " + std::to_string(m_Points) + " points and " + std::to_string(m_Cells) +
                 " cells, more than a file of " + std::to_string(m_Bytes.size()) + " bytes can hold" +
                 (m_Compressed ? " even compressed" : ""));
    }
    for (const XMLArray & array : m_Arrays)
    {
      this->CheckArrayData(array);
    }
  }

private:
  [[noreturn]] void
  Fail(const std::string & message) const
  {
    itkGenericExceptionMacro("'" << m_FileName << "': " << message);
  }

  Int
  CountAttribute(const XMLTag & tag, const std::string & name)
  {
    const auto it = tag.Attributes.find(name);
    if (it == tag.Attributes.end())
    {
      return 0;
    }
    Int value = -1;
    if (!ParseInteger(it->second, value) || value < 0 || value > MaximumCount)
    {
      this->Fail("<" + tag.Name + "> has " + name + "=\"" + it->second.substr(0, 40) + "\", not a count");
    }
    return value;
  }

  void
  FileTag(const XMLTag & tag)
  {
    const auto type = tag.Attributes.find("type");
    if (type == tag.Attributes.end() || type->second != "UnstructuredGrid")
    {
      this->Fail("<VTKFile> holds a " +
                 (type == tag.Attributes.end() ? std::string("dataset of no type") : type->second) +
                 ", not an UnstructuredGrid");
    }
    const auto header = tag.Attributes.find("header_type");
    if (header != tag.Attributes.end() && header->second != "UInt32" && header->second != "UInt64")
    {
      this->Fail("<VTKFile> has header_type=\"" + header->second + "\" (UInt32 or UInt64 expected)");
    }
    const auto compressor = tag.Attributes.find("compressor");
    m_Compressed = compressor != tag.Attributes.end();
    if (m_Compressed)
    {
      if (compressor->second == "vtkZLibDataCompressor")
      {
        m_Compressor = vtkSmartPointer<vtkZLibDataCompressor>::New();
      }
      else if (compressor->second == "vtkLZ4DataCompressor")
      {
        m_Compressor = vtkSmartPointer<vtkLZ4DataCompressor>::New();
      }
      else if (compressor->second == "vtkLZMADataCompressor")
      {
        m_Compressor = vtkSmartPointer<vtkLZMADataCompressor>::New();
      }
      else
      {
        this->Fail("<VTKFile> has the unknown compressor \"" + compressor->second.substr(0, 40) + "\"");
      }
    }
    m_HeaderBytes = header != tag.Attributes.end() && header->second == "UInt64" ? 8 : 4;
    const auto order = tag.Attributes.find("byte_order");
    m_BigEndian = order != tag.Attributes.end() && order->second == "BigEndian";
  }

  void
  AppendedDataTag(const XMLTag & tag)
  {
    const auto encoding = tag.Attributes.find("encoding");
    m_AppendedBase64 = encoding == tag.Attributes.end() || encoding->second != "raw";
    std::size_t p = m_Position;
    while (p < m_Bytes.size() && IsSpace(m_Bytes[p]))
    {
      ++p;
    }
    m_AppendedStart = p < m_Bytes.size() && m_Bytes[p] == '_' ? p + 1 : p;
  }

  // An unsigned integer of `size` bytes in the file's byte order.
  std::uint64_t
  Word(const std::string & data, std::size_t at, Int size) const
  {
    std::uint64_t v = 0;
    for (Int b = 0; b < size; ++b)
    {
      const Int k = m_BigEndian ? b : size - 1 - b;
      v = (v << 8) | static_cast<unsigned char>(data[at + static_cast<std::size_t>(k)]);
    }
    return v;
  }

  // Reads `count` bytes of an array's binary block (header first), raw or base64; fewer if the file ends.
  std::string
  BlockBytes(const XMLArray & array, Int count) const
  {
    std::size_t start = array.InlinePosition;
    bool        base64 = true;
    if (array.Format == "appended")
    {
      if (m_AppendedStart == std::string::npos)
      {
        this->Fail("DataArray '" + array.Name + "' is appended, but the file has no <AppendedData>");
      }
      start = m_AppendedStart + static_cast<std::size_t>(array.Offset);
      base64 = m_AppendedBase64;
    }
    else
    {
      while (start < m_Bytes.size() && IsSpace(m_Bytes[start]))
      {
        ++start;
      }
    }
    if (start > m_Bytes.size())
    {
      this->Fail("DataArray '" + array.Name + "' starts at offset " + std::to_string(array.Offset) +
                 ", past the end of the file");
    }
    if (base64)
    {
      return DecodeBase64(m_Bytes, start, count);
    }
    return m_Bytes.substr(start,
                          static_cast<std::size_t>(std::min<Int>(count, static_cast<Int>(m_Bytes.size() - start))));
  }

  // The binary block header VTK reads before allocating: byte counts (uncompressed) or block counts and
  // sizes (compressed) bounded by the file; the offsets of the cells decoded and checked, because VTK
  // allocates the connectivity from the last one.
  void
  CheckArrayData(const XMLArray & array)
  {
    const bool isOffsets = array.Parent == "Cells" && array.Name == "offsets";
    const Int  cells = array.Piece < m_PieceCells.size() ? m_PieceCells[array.Piece] : 0;
    if (array.Format == "ascii")
    {
      if (isOffsets)
      {
        std::vector<Int> offsets;
        std::size_t      p = array.InlinePosition;
        while (static_cast<Int>(offsets.size()) < cells)
        {
          while (p < m_Bytes.size() && IsSpace(m_Bytes[p]))
          {
            ++p;
          }
          const std::size_t begin = p;
          while (p < m_Bytes.size() && !IsSpace(m_Bytes[p]) && m_Bytes[p] != '<')
          {
            ++p;
          }
          Int value = 0;
          if (p == begin || !ParseInteger(m_Bytes.substr(begin, p - begin), value))
          {
            this->Fail("the cell offsets hold " + std::to_string(offsets.size()) + " integers; the piece has " +
                       std::to_string(cells) + " cells");
          }
          offsets.push_back(value);
        }
        this->CheckOffsets(offsets);
        this->NoteCellIds(array.Piece, m_LastOffsets, offsets.empty() ? 0 : offsets.back());
      }
      return;
    }
    if (array.Format != "binary" && array.Format != "appended")
    {
      this->Fail("DataArray '" + array.Name + "' has format=\"" + array.Format.substr(0, 40) +
                 "\" (ascii, binary or appended)");
    }
    const Int word = m_HeaderBytes;
    // What the block can hold at most: the rest of the file (3 bytes per 4 base64 characters).
    const Int   available = static_cast<Int>(m_Bytes.size());
    const Int   valueSize = XMLTypeSize(array.Type);
    std::string data;
    if (!m_Compressed)
    {
      const std::string header = this->BlockBytes(array, word);
      if (static_cast<Int>(header.size()) < word)
      {
        this->Fail("DataArray '" + array.Name + "': the file ends inside its data header");
      }
      const std::uint64_t size = this->Word(header, 0, word);
      if (size > static_cast<std::uint64_t>(available))
      {
        this->Fail("DataArray '" + array.Name + "' declares " + std::to_string(size) + " bytes of data in a file of " +
                   std::to_string(available) + " bytes");
      }
      this->CheckDataSize(array, static_cast<Int>(size));
      this->NoteConnectivityBytes(array, static_cast<Int>(size));
      // All of the data, decoded: VTK's reader gives up part-way through a short or badly encoded block.
      data = this->BlockBytes(array, word + static_cast<Int>(size)).substr(static_cast<std::size_t>(word));
      if (data.size() < size)
      {
        this->Fail("DataArray '" + array.Name + "': its data end after " + std::to_string(data.size()) + " of " +
                   std::to_string(size) + " bytes (the file is cut short or not valid base64)");
      }
      if (!isOffsets)
      {
        return;
      }
    }
    else
    {
      std::string header = this->BlockBytes(array, 3 * word);
      if (static_cast<Int>(header.size()) < 3 * word)
      {
        this->Fail("DataArray '" + array.Name + "': the file ends inside its compression header");
      }
      const std::uint64_t blocks = this->Word(header, 0, word);
      const std::uint64_t blockSize = this->Word(header, static_cast<std::size_t>(word), word);
      const std::uint64_t lastSize = this->Word(header, static_cast<std::size_t>(2 * word), word);
      if (blocks > static_cast<std::uint64_t>(available / word) ||
          blockSize > static_cast<std::uint64_t>(available * MaximumCompressionRatio) || lastSize > blockSize)
      {
        this->Fail("DataArray '" + array.Name + "' declares " + std::to_string(blocks) + " compressed blocks of " +
                   std::to_string(blockSize) + " bytes (last " + std::to_string(lastSize) + ") in a file of " +
                   std::to_string(available) + " bytes");
      }
      const Int decoded =
        blocks == 0 ? 0 : static_cast<Int>((blocks - 1) * blockSize + (lastSize != 0 ? lastSize : blockSize));
      this->CheckDataSize(array, decoded);
      this->NoteConnectivityBytes(array, decoded);
      const Int headerSize = (3 + static_cast<Int>(blocks)) * word;
      header = this->BlockBytes(array, headerSize);
      if (static_cast<Int>(header.size()) < headerSize)
      {
        this->Fail("DataArray '" + array.Name + "': the file ends inside its compression header");
      }
      std::vector<std::uint64_t> compressedSizes(static_cast<std::size_t>(blocks));
      std::uint64_t              total = 0;
      for (std::size_t b = 0; b < compressedSizes.size(); ++b)
      {
        compressedSizes[b] = this->Word(header, static_cast<std::size_t>((3 + static_cast<Int>(b)) * word), word);
        total += std::min<std::uint64_t>(compressedSizes[b], static_cast<std::uint64_t>(available) + 1);
        if (total > static_cast<std::uint64_t>(available))
        {
          this->Fail("DataArray '" + array.Name + "': its compressed blocks add up to more than the file's " +
                     std::to_string(available) + " bytes");
        }
      }
      // Every block decompressed: VTK's reader gives up part-way through a corrupt one.
      const std::string all = this->BlockBytes(array, headerSize + static_cast<Int>(total));
      std::size_t       at = static_cast<std::size_t>(headerSize);
      for (std::size_t b = 0; b < compressedSizes.size(); ++b)
      {
        const std::size_t out = (b + 1 == compressedSizes.size() && lastSize != 0) ? lastSize : blockSize;
        if (at + compressedSizes[b] > all.size())
        {
          this->Fail("DataArray '" + array.Name + "': the file ends inside compressed block " + std::to_string(b));
        }
        std::string       block(out, '\0');
        const std::size_t got = m_Compressor->Uncompress(reinterpret_cast<const unsigned char *>(all.data() + at),
                                                         compressedSizes[b],
                                                         reinterpret_cast<unsigned char *>(&block[0]),
                                                         out);
        if (got != out)
        {
          this->Fail("DataArray '" + array.Name + "': compressed block " + std::to_string(b) + " does not decompress");
        }
        if (isOffsets)
        {
          data += block;
        }
        at += compressedSizes[b];
      }
    }
    if (!isOffsets)
    {
      return;
    }
    if (valueSize != 4 && valueSize != 8)
    {
      this->Fail("the cell offsets have the type " + array.Type + " (Int32 or Int64 expected)");
    }
    if (static_cast<Int>(data.size()) < cells * valueSize)
    {
      this->Fail("the cell offsets hold " + std::to_string(static_cast<Int>(data.size()) / valueSize) +
                 " values; the piece has " + std::to_string(cells) + " cells");
    }
    std::vector<Int> offsets(static_cast<std::size_t>(cells));
    for (std::size_t c = 0; c < offsets.size(); ++c)
    {
      std::uint64_t v = this->Word(data, c * static_cast<std::size_t>(valueSize), valueSize);
      if (valueSize == 4 && array.Type == "Int32" && (v >> 31) != 0)
      {
        v |= ~std::uint64_t{ 0 } << 32;
      }
      offsets[c] =
        v > static_cast<std::uint64_t>(MaximumCount) && (v >> 63) == 0 ? MaximumCount + 1 : static_cast<Int>(v);
    }
    this->CheckOffsets(offsets);
    this->NoteCellIds(array.Piece, m_LastOffsets, offsets.empty() ? 0 : offsets.back());
  }

  // A piece's binary connectivity must hold exactly the ids its offsets use, whichever of the two comes first:
  // VTK 9.1 reads the ids the offsets say from the connectivity and crashed on one with no compressed blocks.
  void
  NoteCellIds(std::size_t piece, std::map<std::size_t, Int> & into, Int ids)
  {
    into[piece] = ids;
    const auto held = m_ConnectivityIds.find(piece);
    const auto used = m_LastOffsets.find(piece);
    if (held != m_ConnectivityIds.end() && used != m_LastOffsets.end() && held->second != used->second)
    {
      this->Fail("the connectivity holds " + std::to_string(held->second) + " point ids; the cell offsets use " +
                 std::to_string(used->second));
    }
  }

  void
  NoteConnectivityBytes(const XMLArray & array, Int bytes)
  {
    const Int valueSize = XMLTypeSize(array.Type);
    if (array.Parent == "Cells" && array.Name == "connectivity" && valueSize > 0)
    {
      if (bytes % valueSize != 0)
      {
        this->Fail("the connectivity holds " + std::to_string(bytes) + " bytes, not a whole number of " + array.Type +
                   " ids");
      }
      this->NoteCellIds(array.Piece, m_ConnectivityIds, bytes / valueSize);
    }
  }

  // A block holds exactly its tuples: VTK's reader fails part-way (and leaks) on any other size.
  void
  CheckDataSize(const XMLArray & array, Int bytes) const
  {
    const Int valueSize = XMLTypeSize(array.Type);
    if (valueSize == 0 || array.Piece >= m_PieceCells.size())
    {
      return;
    }
    Int tuples = -1;
    if (array.Parent == "PointData" || array.Parent == "Points")
    {
      tuples = m_PiecePoints[array.Piece];
    }
    else if (array.Parent == "CellData" || (array.Parent == "Cells" && array.Name != "connectivity"))
    {
      tuples = m_PieceCells[array.Piece];
    }
    if (tuples >= 0 && bytes != tuples * array.Components * valueSize)
    {
      this->Fail("DataArray '" + array.Name + "' holds " + std::to_string(bytes) + " bytes of data; its " +
                 std::to_string(tuples) + " tuples of " + std::to_string(array.Components) + " " + array.Type +
                 " take " + std::to_string(tuples * array.Components * valueSize));
    }
  }

  // XML offsets are the end of each cell's connectivity (no leading 0).
  void
  CheckOffsets(const std::vector<Int> & offsets) const
  {
    const std::size_t bad = FirstBadCellEnd(offsets, 0, 0);
    if (bad < offsets.size())
    {
      this->Fail("the cell offsets go from " + std::to_string(bad == 0 ? 0 : offsets[bad - 1]) + " to " +
                 std::to_string(offsets[bad]) + " at cell " + std::to_string(bad) + " (they must increase by 1 to " +
                 std::to_string(MaximumPointsPerCell) + " per cell)");
    }
  }

  void
  DataArrayTag(const XMLTag & tag)
  {
    const auto        nameIt = tag.Attributes.find("Name");
    const std::string name = nameIt == tag.Attributes.end() ? std::string() : nameIt->second;
    const auto        components = tag.Attributes.find("NumberOfComponents");
    if (components != tag.Attributes.end())
    {
      Int value = -1;
      if (!ParseInteger(components->second, value) || value < 1 || value > MaximumComponents)
      {
        this->Fail("DataArray '" + name + "' has NumberOfComponents=\"" + components->second.substr(0, 40) +
                   "\" (1 to " + std::to_string(MaximumComponents) + " accepted)");
      }
    }
    static const std::set<std::string> types = { "Int8",   "UInt8",   "Int16",   "UInt16", "Int32", "UInt32", "Int64",
                                                 "UInt64", "Float32", "Float64", "String", "Char",  "UChar",  "Bit" };
    const auto                         type = tag.Attributes.find("type");
    if (type == tag.Attributes.end() || types.count(type->second) == 0)
    {
      this->Fail("DataArray '" + name + "' has no known type (" +
                 (type == tag.Attributes.end() ? std::string("none") : type->second.substr(0, 40)) + ")");
    }
    const std::string parent = m_Open.empty() ? std::string() : m_Open.back();
    if ((parent == "PointData" || parent == "CellData") && !m_Names.insert(name).second)
    {
      this->Fail(parent + " has two arrays named '" + name + "'");
    }
    XMLArray record;
    record.Name = name;
    record.Parent = parent;
    // VTK reads an array from the appended data whenever it has an offset, whatever its format says (a file
    // whose format attribute was lost still has its compressed blocks read): screen it as VTK will read it.
    const auto format = tag.Attributes.find("format");
    record.Format = tag.Attributes.count("offset") != 0 ? std::string("appended")
                    : format == tag.Attributes.end()    ? std::string("ascii")
                                                        : format->second;
    record.Type = type->second;
    record.InlinePosition = m_Position;
    record.Piece = m_PieceCells.empty() ? 0 : m_PieceCells.size() - 1;
    if (components != tag.Attributes.end())
    {
      (void)ParseInteger(components->second, record.Components);
    }
    if (parent == "Points" && record.Components != 3)
    {
      this->Fail("the Points array has " + std::to_string(record.Components) + " components, not 3");
    }
    if (record.Format == "appended")
    {
      record.Offset = this->CountAttribute(tag, "offset");
    }
    if (record.Format != "ascii" || (parent == "Cells" && name == "offsets"))
    {
      m_Arrays.push_back(record);
    }
  }

  // Reads the next tag, skipping text, comments, processing instructions and CDATA.
  bool
  NextTag(XMLTag & tag)
  {
    while (true)
    {
      m_Position = m_Bytes.find('<', m_Position);
      if (m_Position == std::string::npos)
      {
        m_Position = m_Bytes.size();
        return false;
      }
      if (m_Bytes.compare(m_Position, 4, "<!--") == 0)
      {
        this->SkipPast("-->");
        continue;
      }
      if (m_Bytes.compare(m_Position, 2, "<?") == 0 || m_Bytes.compare(m_Position, 2, "<!") == 0)
      {
        this->SkipPast(">");
        continue;
      }
      break;
    }
    tag = XMLTag();
    ++m_Position;
    if (m_Position < m_Bytes.size() && m_Bytes[m_Position] == '/')
    {
      tag.Closing = true;
      ++m_Position;
    }
    while (m_Position < m_Bytes.size() && !IsSpace(m_Bytes[m_Position]) && m_Bytes[m_Position] != '>' &&
           m_Bytes[m_Position] != '/')
    {
      tag.Name += m_Bytes[m_Position++];
    }
    while (true)
    {
      while (m_Position < m_Bytes.size() && IsSpace(m_Bytes[m_Position]))
      {
        ++m_Position;
      }
      if (m_Position >= m_Bytes.size())
      {
        this->Fail("the file ends inside the <" + tag.Name + "> tag");
      }
      if (m_Bytes[m_Position] == '>')
      {
        ++m_Position;
        return true;
      }
      if (m_Bytes.compare(m_Position, 2, "/>") == 0)
      {
        tag.SelfClosing = true;
        m_Position += 2;
        return true;
      }
      std::string attribute;
      while (m_Position < m_Bytes.size() && m_Bytes[m_Position] != '=' && !IsSpace(m_Bytes[m_Position]) &&
             m_Bytes[m_Position] != '>')
      {
        attribute += m_Bytes[m_Position++];
      }
      while (m_Position < m_Bytes.size() && IsSpace(m_Bytes[m_Position]))
      {
        ++m_Position;
      }
      if (m_Position >= m_Bytes.size() || m_Bytes[m_Position] != '=')
      {
        this->Fail("attribute '" + attribute.substr(0, 40) + "' of <" + tag.Name + "> has no value");
      }
      ++m_Position;
      while (m_Position < m_Bytes.size() && IsSpace(m_Bytes[m_Position]))
      {
        ++m_Position;
      }
      if (m_Position >= m_Bytes.size() || (m_Bytes[m_Position] != '"' && m_Bytes[m_Position] != '\''))
      {
        this->Fail("attribute '" + attribute.substr(0, 40) + "' of <" + tag.Name + "> is not quoted");
      }
      const char        quote = m_Bytes[m_Position++];
      const std::size_t end = m_Bytes.find(quote, m_Position);
      if (end == std::string::npos)
      {
        this->Fail("the file ends inside attribute '" + attribute.substr(0, 40) + "' of <" + tag.Name + ">");
      }
      if (!tag.Attributes.emplace(attribute, m_Bytes.substr(m_Position, end - m_Position)).second)
      {
        this->Fail("<" + tag.Name + "> has two attributes '" + attribute.substr(0, 40) + "'");
      }
      m_Position = end + 1;
    }
  }

  void
  SkipPast(const char * end)
  {
    const std::size_t found = m_Bytes.find(end, m_Position);
    m_Position = found == std::string::npos ? m_Bytes.size() : found + std::char_traits<char>::length(end);
  }

  const std::string &                m_Bytes;
  const std::string &                m_FileName;
  std::size_t                        m_Position = 0;
  bool                               m_Compressed = false;
  vtkSmartPointer<vtkDataCompressor> m_Compressor;
  Int                                m_HeaderBytes = 4;
  bool                               m_BigEndian = false;
  bool                               m_AppendedBase64 = true;
  std::size_t                        m_AppendedStart = std::string::npos;
  std::vector<Int>                   m_PieceCells;
  std::vector<Int>                   m_PiecePoints;
  std::map<std::size_t, Int>         m_ConnectivityIds; // per piece: ids its binary connectivity holds
  std::map<std::size_t, Int>         m_LastOffsets;     // per piece: the ids its offsets say the cells use
  std::vector<XMLArray>              m_Arrays;
  Int                                m_Points = 0;
  Int                                m_Cells = 0;
  std::vector<std::string>           m_Open;
  std::set<std::string>              m_Names;
};
} // namespace

void
ScreenLegacy(const std::string & bytes, const std::string & fileName)
{
  LegacyScanner(bytes, fileName).Run();
}

void
ScreenXML(const std::string & bytes, const std::string & fileName)
{
  XMLScanner(bytes, fileName).Run();
}

void
ScreenFile(const std::string & fileName, bool isXML)
{
  std::ifstream in(fileName.c_str(), std::ios::binary);
  if (!in)
  {
    itkGenericExceptionMacro("cannot open '" << fileName << "' for reading");
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
  {
    itkGenericExceptionMacro("cannot read '" << fileName << "'");
  }
  if (isXML)
  {
    ScreenXML(bytes, fileName);
  }
  else
  {
    ScreenLegacy(bytes, fileName);
  }
}
} // namespace VTKFileScreening
} // namespace itk
