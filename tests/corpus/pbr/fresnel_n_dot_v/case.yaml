description: "Schlick's Fresnel from n·v instead of h·v"
expect: fail
family: brdf
hint: "looks like Fresnel was computed from n·v: for a light it uses h·v, the angle between v and the microfacet normal h"
