// A downstream program: links dbm::dbm found through find_package(dbm) and checks one DBM.
#include <dbm/dbm.hpp>
#include <iostream>

int main() {
  dbm::MatrixX2d sole(4, 2);
  sole << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  const dbm::BalanceMatrix d = dbm::balanceMatrix(dbm::Contact::surface(sole, dbm::FrictionCone::typeA(0.5, 4)));
  dbm::Vector6d standing;
  standing << 0, 0, 700, 0, 0, 0;
  std::cout << "consumer: DBM with " << d.Z.rows() << " rows; standing load "
            << (d.contains(standing) ? "holds" : "fails") << "\n";
  return d.Z.rows() == 16 && d.contains(standing) ? 0 : 1;
}
