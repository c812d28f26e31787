#version 330 core
// The normal matrix in the fragment shader; the spot factor from the half-angle written as an if/else chain.

in vec3 opos;
in vec3 onorm;

out vec4 fragColor;

uniform mat4 model_matrix, view_matrix;
uniform int num_lights;
uniform vec4 light_position[4], Ia[4], Id[4], Is[4];
uniform vec3 attenuation[4], spot_direction[4];
uniform float spot_cutoff[4], spot_exponent[4];
uniform vec4 Ka, Kd, Ks;
uniform float shininess;

void main()
{
    mat4 mv = view_matrix * model_matrix;
    vec3 p = (mv * vec4(opos, 1.0)).xyz;
    vec3 n = normalize(inverse(transpose(mat3(mv))) * onorm);
    vec3 v = -normalize(p);
    vec3 color = vec3(0.0);
    for (int i = 0; i < 4; ++i)
    {
        if (i >= num_lights)
            break;
        color += vec3(Ka * Ia[i]);
        vec4 lpos = view_matrix * light_position[i];
        vec3 l = normalize(lpos.xyz - p);
        float d = length(lpos.xyz - p);
        float spot;
        if (spot_cutoff[i] == 180.0)
            spot = 1.0;
        else if (dot(-l, normalize(mat3(view_matrix) * spot_direction[i])) >= cos(spot_cutoff[i] * 3.14159265358979 / 180.0))
            spot = pow(dot(-l, normalize(mat3(view_matrix) * spot_direction[i])), spot_exponent[i]);
        else
            spot = 0.0;
        if (spot == 0.0)
            continue;
        float denominator = attenuation[i].x + attenuation[i].y * d + attenuation[i].z * pow(d, 2.0);
        vec3 h = normalize(v + l);
        vec3 diffuse = max(vec3(Kd * Id[i]) * dot(n, l), 0.0);
        vec3 specular = vec3(Ks * Is[i]) * pow(max(dot(h, n), 0.0), shininess);
        color += spot * (diffuse + specular) / denominator;
    }
    fragColor = vec4(color, 1.0);
}
