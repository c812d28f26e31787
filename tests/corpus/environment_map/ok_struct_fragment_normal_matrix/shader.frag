#version 330 core
in vec3 object_position;
in vec3 object_normal;

out vec4 fragColor;

uniform mat4 model_matrix;
uniform vec3 camera_position;
uniform vec4 light_position, Ia, Id, Is, Ka, Kd, Ks;
uniform float shininess;
uniform float reflectivity;
uniform samplerCube env_map;

struct Surface { vec3 position; vec3 normal; };

Surface world_surface()
{
    Surface s;
    s.position = (model_matrix * vec4(object_position, 1.0)).xyz;
    s.normal = normalize(transpose(inverse(mat3(model_matrix))) * object_normal);
    return s;
}

void main()
{
    Surface s = world_surface();
    vec3 v = normalize(camera_position - s.position);
    vec3 l = light_position.w == 0.0 ? normalize(light_position.xyz) : normalize(light_position.xyz - s.position);
    vec3 h = normalize(l + v);
    vec3 ambient = Ka.rgb * Ia.rgb;
    vec3 diffuse = max(Kd.rgb * dot(l, s.normal) * Id.rgb, 0.0);
    vec3 specular = Ks.rgb * Is.rgb * pow(max(dot(s.normal, h), 0.0), shininess);
    vec3 sky = texture(env_map, reflect(-v, s.normal)).rgb;
    fragColor = vec4(mix(ambient + diffuse + specular, sky, reflectivity), 1.0);
}
