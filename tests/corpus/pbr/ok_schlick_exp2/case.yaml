description: "Schlick's Fresnel in Unreal's spherical-Gaussian form, exp2((−5.55473·h·v − 6.98316)·h·v)"
expect: pass
