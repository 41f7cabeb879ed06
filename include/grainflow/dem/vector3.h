#ifndef grainflow_dem_vector3_h
#define grainflow_dem_vector3_h

#include <cmath>

namespace grainflow
{
  namespace dem
  {
    constexpr double pi = 3.14159265358979323846;

    /**
     * A 3-vector of doubles for the DEM module, which has no deal.II
     * dependency (DESIGN.md): plain data, so that arrays of it are
     * contiguous and the inner loops inline.
     */
    struct Vector3
    {
      double x = 0., y = 0., z = 0.;

      double &
      operator[](const unsigned int i)
      {
        return i == 0 ? x : (i == 1 ? y : z);
      }
      double
      operator[](const unsigned int i) const
      {
        return i == 0 ? x : (i == 1 ? y : z);
      }
      Vector3 &
      operator+=(const Vector3 &b)
      {
        x += b.x;
        y += b.y;
        z += b.z;
        return *this;
      }
      Vector3 &
      operator-=(const Vector3 &b)
      {
        x -= b.x;
        y -= b.y;
        z -= b.z;
        return *this;
      }
      Vector3 &
      operator*=(const double s)
      {
        x *= s;
        y *= s;
        z *= s;
        return *this;
      }
    };

    inline Vector3
    operator+(Vector3 a, const Vector3 &b)
    {
      return a += b;
    }
    inline Vector3
    operator-(Vector3 a, const Vector3 &b)
    {
      return a -= b;
    }
    inline Vector3
    operator-(const Vector3 &a)
    {
      return {-a.x, -a.y, -a.z};
    }
    inline Vector3
    operator*(const double s, Vector3 a)
    {
      return a *= s;
    }
    inline Vector3
    operator*(Vector3 a, const double s)
    {
      return a *= s;
    }
    inline double
    dot(const Vector3 &a, const Vector3 &b)
    {
      return a.x * b.x + a.y * b.y + a.z * b.z;
    }
    inline Vector3
    cross(const Vector3 &a, const Vector3 &b)
    {
      return {a.y * b.z - a.z * b.y,
              a.z * b.x - a.x * b.z,
              a.x * b.y - a.y * b.x};
    }
    inline double
    norm(const Vector3 &a)
    {
      return std::sqrt(dot(a, a));
    }
  } // namespace dem
} // namespace grainflow

#endif
