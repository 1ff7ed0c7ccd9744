#pragma once
// The field the field-table tests add to the list, with no other edit anywhere: two values
// per particle, kept in every scene, sent to another rank's ghosts at each rebuild.
#define HOPPER_EXTRA_PARTICLE_FIELDS(X) X(Real, tag, 2, kAlways, kRebuild, kState)
